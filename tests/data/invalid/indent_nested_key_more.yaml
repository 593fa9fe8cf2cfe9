# expect: 22:4: patterns: line 22 is indented differently from the lines above it: it starts in column 4, line 21 in column 3; keys of one mapping must start in the same column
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
goal_reps: [12, 12, 12,  12, 12, 12,  10, 10, 10,     # active: abduction, flexion, rotation
            8, 8, 6,     8, 8, 6,     6, 6, 5]         # resistive
feedback: after_block
evaluate:
  patients: [../../../patients]
   patterns: [../../../patients/patterns]
  policies: [fixed, heuristic, oracle, belief, ../../../policies/rich_q.yaml]
  episodes: 300
  seed: 11
