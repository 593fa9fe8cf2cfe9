# A 72-year-old after a left-sided stroke, ability 2: the starter plan (physio init) edited
# as a physiotherapist would (issue 25). Valid, but three of its limits do not do what was
# meant; tests/test_plan_warnings.py asserts each warning.
kind: plan
name: stroke_left
title: After a left-sided stroke, ability 2
description: >-
  72 years old, left hemiparesis after a stroke: assisted, then active movements, in
  short sets of 3 to 5.
ability: 2
side: left
phases: [assistive, active]
blocks: [abduction, flexion, rotation]
sets_per_block: 3
goal_reps:
  assistive: {abduction: 5, flexion: 4, rotation: 3}
  active: {abduction: 4, flexion: 3, rotation: 3}
feedback: after_block            # kept from the starter plan
rest: {between_sets: 60, between_blocks: 120}
safety:
  min_reps: 2
  max_reps: 8
  max_increase: "25%"            # kept from the starter plan
  stop_if_pe_at_least: 7         # "very hard": stop that exercise
  on_high_pe: end_block
  rest_seconds: 60               # kept from the starter plan
evaluate:
  patients: [low_performer, average_performer]
  patterns: [struggling_day, slow_decline, linear]
  policies: [fixed, heuristic, oracle]
  episodes: 20
  seed: 2
