# expect: 17:19: goal_reps, item 3: expected a whole number, got 'six'
# yaml-language-server: $schema=../../../schemas/plan.schema.json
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
goal_reps: [8, 8, six, 8, 8, 6]  # one per block
feedback: after_block
evaluate:
  patients: [../../../patients]
  patterns: [../../../patients/patterns]
  policies: [fixed, heuristic, oracle, belief, ../../../policies/rich_q.yaml]
  episodes: 300
  seed: 11
