# yaml-language-server: $schema=../../../schemas/plan.schema.json
# Known-answer plan: 2 sets (one block per phase, one set per block) of 10 goal reps,
# a noise-free patient at 70% of goal: every set's baseline is exactly 7 reps, so the
# best instruction is always -30% (7 reps: achieved == baseline, PE 3, reward 1).
kind: plan
name: tiny
ability: 2
phases: [assistive, active]
blocks: [abduction]
sets_per_block: 1
goal_reps: 10
feedback: after_block
evaluate:
  patients: [patients]
  patterns: [patterns/flat_70.yaml]
  policies: [fixed, oracle]
  episodes: 20
  seed: 0
