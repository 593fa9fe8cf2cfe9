# yaml-language-server: $schema=../schemas/plan.schema.json
#
# A clinician-style plan for a patient early in shoulder rehabilitation (ability 2):
# supported (assistive) work first, then unsupported (active) work. External rotation
# is the most demanding movement after a proximal humerus fracture, so it has fewer reps.
kind: plan
name: early_mobility
title: Early mobility after shoulder fracture
description: >-
  Ability 2: assistive then active phases. Abduction and flexion at 8 reps per set,
  external rotation at 6. The robot asks about exertion after every block.
ability: 2
phases: [assistive, active]
blocks: [abduction, flexion, rotation]
sets_per_block: 3
goal_reps:                       # the same goals in both phases
  abduction: 8
  flexion: 8
  rotation: 6
feedback: after_block
rest: {between_sets: 30, between_blocks: 60}   # seconds; the robot announces each rest
rep_seconds: 4                   # slow, controlled reps early in rehabilitation
safety:                          # limits no policy or operator may cross
  min_reps: 2                    # a set of one rep is not worth the set-up
  max_reps: 10                   # early rehabilitation: never more than 10 in a set
  max_increase: 2                # at most two more than the previous instruction (a quarter of 8)
  stop_if_pe_at_least: 8         # "very hard" or above: rest, then no increase
  on_high_pe: rest
  rest_seconds: 90
  ease_off_after: {below_percent: 60, sets: 2}   # two sets well short: ask for what was managed
  max_sets_at_high_pe: {pe_at_least: 9, sets: 2} # two near-maximal answers end the session
evaluate:
  patients: [../patients/low_performer.yaml, ../patients/average_performer.yaml]
  patterns:
    - ../patients/patterns/struggling_day.yaml
    - ../patients/patterns/slow_decline.yaml
    - ../patients/patterns/linear.yaml
  # belief_q and rich_q were trained on the 10-rep paper plan and its cohort: here (8- and
  # 6-rep sets, a two-patient, three-pattern cohort) belief_q meets states it never
  # visited in training in about 9% of sets, where it follows the heuristic rule
  # (docs/learning.md, "Where it carries over").
  policies: [fixed, heuristic, oracle, belief, ../policies/rich_q.yaml, ../policies/belief_q.yaml]
  episodes: 300
  seed: 7
