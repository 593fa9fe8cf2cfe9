# yaml-language-server: $schema=../schemas/plan.schema.json
#
# A clinician-style plan for a patient regaining strength (ability 5): active range of
# motion work, then the same exercises against a resistance band. Resistive sets are
# shorter; the last set of each resistive block eases off.
kind: plan
name: strengthening
title: Strengthening with resistance bands
description: >-
  Ability 5: active then resistive phases; 12 reps per active set, 8-8-6 per
  resistive block. The robot asks about exertion after every block.
ability: 5                       # abilities 4-6 do active then resistive
phases: [active, resistive]
blocks: [abduction, flexion, rotation]
sets_per_block: 3
goal_reps: [12, 12, 12,  12, 12, 12,  10, 10, 10,     # active: abduction, flexion, rotation
            8, 8, 6,     8, 8, 6,     6, 6, 5]         # resistive
feedback: after_block
rest: {between_sets: 30, between_blocks: 60}   # seconds; the robot announces each rest
rep_seconds: 3
safety:                          # limits no policy or operator may cross
  min_reps: 3
  max_reps: 16
  max_increase: 3                # whole reps: a percentage of a short set rounds to none
  max_decrease: "50%"            # easing rules may still go lower
  stop_if_pe_at_least: 9         # near-maximal exertion after a block: a longer rest
  on_high_pe: rest
  rest_seconds: 120
  ease_off_after: {below_percent: 50, sets: 2}
  max_sets_at_high_pe: {pe_at_least: 9, sets: 3}
evaluate:
  patients: [../patients]
  patterns: [../patients/patterns]
  policies: [fixed, heuristic, oracle, belief, ../policies/rich_q.yaml, ../policies/belief_q.yaml]
  episodes: 300
  seed: 11
