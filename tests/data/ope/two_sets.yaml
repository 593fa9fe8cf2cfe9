# Two sets (one abduction set per phase), asked after each, rewarded by what a live
# session logs: the plan of the hand-written live logs in tests/data/ope/live.
kind: plan
name: two_sets
title: Two sets, asked after each
ability: 2
phases: [assistive, active]
blocks: [abduction]
sets_per_block: 1
goal_reps: 10
feedback: after_set
evaluate:
  patients: [../../../patients]
  patterns: [../../../patients/patterns/linear.yaml]
  policies: [fixed, heuristic]
  episodes: 10
  seed: 0
  reward: counted.yaml
