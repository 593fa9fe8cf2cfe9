# yaml-language-server: $schema=../schemas/plan.schema.json
#
# A clinician-style plan with exercises beyond the paper's three: pendulum circles (in the
# shipped exercise catalogue, perception/exercises.yaml), scaption (declared by the clinic
# itself in plans/exercises/clinic.yaml) and internal rotation (shipped). Evaluated with the
# built-in policies only, so physio run trains nothing for it.
kind: plan
name: gentle_mobility
title: Gentle mobility with pendulum, scaption and internal rotation
description: >-
  Ability 2: assistive then active phases of three exercises the paper did not use, two
  sets each. Pendulum circles warm the shoulder up; scaption and internal rotation at 6
  reps. The robot asks about exertion after every block.
ability: 2
phases: [assistive, active]
blocks: [pendulum, scaption, internal_rotation]
sets_per_block: 2
goal_reps:
  pendulum: 10
  scaption: 6
  internal_rotation: 6
feedback: after_block
rest: {between_sets: 30, between_blocks: 60}
rep_seconds: 4
safety:
  min_reps: 2
  max_reps: 12
  stop_if_pe_at_least: 8
  on_high_pe: rest
  rest_seconds: 90
evaluate:
  patients: [low_performer, average_performer]
  patterns: [struggling_day, slow_decline, linear]
  policies: [fixed, heuristic, oracle]
  episodes: 200
  seed: 5
