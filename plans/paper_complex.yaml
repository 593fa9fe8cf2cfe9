# yaml-language-server: $schema=../schemas/plan.schema.json
#
# The paper's "more complex exercise plan": 7 goal reps in every set except the first
# block of rotation exercises (sets 7, 8, 9), which is 9. Evaluated with the linear
# pattern in the paper; here with every pattern.
kind: plan
name: paper_complex
title: Paper complex plan, 7 reps with rotation block 1 at 9
description: >-
  Goal reps 7 for all sets besides sets 7-9 (first rotation block), which are 9.
ability: 2
phases: [assistive, active]
blocks: [abduction, flexion, rotation]
sets_per_block: 3
# One number per block, in session order:
#   assistive: abduction, flexion, rotation | active: abduction, flexion, rotation
goal_reps: [7, 7, 9, 7, 7, 7]
feedback: after_block
evaluate:
  patients: [../patients]
  patterns: [../patients/patterns]
  # Built-in rules, the model-based belief policy, and learned agents (trained once by
  # physio run and cached by config hash): the paper's state with Q-learning and with PPO,
  # a richer state with Q-learning, and Q-learning on the posterior of today's capacity.
  policies:
    - fixed
    - heuristic
    - oracle
    - belief
    - ../policies/paper_q.yaml
    - ../policies/paper_ppo.yaml
    - ../policies/rich_q.yaml
    - ../policies/belief_q.yaml
  episodes: 500
  seed: 0
