# yaml-language-server: $schema=../../schemas/plan.schema.json
#
# plans/paper_uniform_10.yaml evaluated on what the robot would really perceive, with the
# paper-like perception error: GPT-4-like exertion scores (bias +0.58, sd 0.6, whole
# numbers: 94% within +-1 of the true score) and an occasional rep miscount. Kept out of
# plans/*.yaml so that `physio run plans/*.yaml` stays short; used by docs/perception.md.
kind: plan
name: paper_uniform_10_paper_sensing
title: Paper evaluation plan, with the paper-like perception error
description: >-
  Standardized upper-limb session (two phases of abduction, flexion and external
  rotation blocks, three sets each) with 10 goal reps in every set, as used for the
  paper's results figures.
ability: 2                       # abilities 1-3 do assistive then active
phases: [assistive, active]
blocks: [abduction, flexion, rotation]
sets_per_block: 3                # 2 phases x 3 blocks x 3 sets = 18 sets
goal_reps: 10
feedback: after_block            # "How did you find that exercise?" after each block
evaluate:
  patients: [../../patients]        # the three Table I tolerance groups
  patterns: [../../patients/patterns]   # the six daily performance patterns
  # Built-in rules, the model-based belief policy, and learned agents (trained once by
  # physio run and cached by config hash): the paper's state with Q-learning and with PPO,
  # and a richer state with Q-learning; then both Q-learning states trained with the
  # paper-like perception error.
  policies:
    - fixed
    - heuristic
    - oracle
    - belief
    - ../../policies/paper_q.yaml
    - ../../policies/paper_ppo.yaml
    - ../../policies/rich_q.yaml
    - ../../policies/paper_q_sensing.yaml
    - ../../policies/rich_q_sensing.yaml
  episodes: 500                  # paper: 500 sessions per profile combination
  seed: 0
  perception:
    reps: {miss_rate: 0.02, extra_rate: 0.02}
    pe: {bias: 0.58, sd: 0.6, round: true, unrecognised_rate: 0.0}
