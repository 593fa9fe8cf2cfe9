# A 45-year-old after a right rotator-cuff repair, ability 5 (issue 25): valid, but a
# percentage increase that rounds down to no rep at all once a set is short.
kind: plan
name: rotator_cuff_right
title: After a right rotator-cuff repair, ability 5
ability: 5
side: right
phases: [active, resistive]
blocks: [abduction, flexion, rotation]
sets_per_block: 3
goal_reps:
  active: {abduction: 10, flexion: 8, rotation: 10}
  resistive: {abduction: 8, flexion: 6, rotation: 8}
feedback: after_set
rest: {between_sets: 30, between_blocks: 90}
safety:
  min_reps: 3
  max_reps: 12
  max_increase: "20%"
  stop_if_pe_at_least: 7
  on_high_pe: rest
  rest_seconds: 90
  ease_off_after: {below_percent: 70, sets: 1}
evaluate:
  patients: [low_performer, average_performer, high_performer]
  patterns: [struggling_day, slow_decline, good_day]
  policies: [fixed, heuristic, oracle]
  episodes: 20
  seed: 5
