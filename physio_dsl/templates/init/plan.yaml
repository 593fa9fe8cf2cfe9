# yaml-language-server: $schema=../schemas/plan.schema.json
#
# A first plan to edit: a patient of ability 5 regaining strength. Active work first, then
# the same exercises against a resistance band, with a goal per phase and exercise.
# Check it with `physio validate plans`, read it set by set with `physio show
# plans/first_plan.yaml`, simulate it with `physio run plans/first_plan.yaml`.
kind: plan
name: first_plan                 # names the report folder: reports/first_plan/
title: Strengthening, ability 5
description: >-
  Ability 5: active then resistive phases, three sets per block. The robot asks about
  exertion after every block.
ability: 5                       # 1-3: assistive then active; 4-6: active then resistive
phases: [active, resistive]
blocks: [abduction, flexion, rotation]
sets_per_block: 3                # 2 phases x 3 blocks x 3 sets = 18 sets
goal_reps:                       # goal reps per phase and exercise (one goal per block)
  active: {abduction: 10, flexion: 10, rotation: 8}
  resistive: {abduction: 8, flexion: 6, rotation: 6}
feedback: after_block            # "How did you find that exercise?" after each block
rest: {between_sets: 30, between_blocks: 60}   # seconds; the robot announces each rest
safety:                          # limits no policy or operator may cross
  min_reps: 3                    # fewest reps any set may ask for
  max_reps: 12                   # most reps any set may ask for
  max_increase: 2                # at most 2 reps more than the set before
  stop_if_pe_at_least: 8         # "very hard" or above: rest, then no increase
  on_high_pe: rest
  rest_seconds: 60
  ease_off_after: {below_percent: 60, sets: 2}   # two sets well short: ask for what was managed
evaluate:
  patients: [low_performer, average_performer, high_performer]   # ids in patients/
  patterns: [struggling_day, linear, good_day]                   # ids in patients/patterns/
  policies: [fixed, heuristic, oracle]   # built-in policies: nothing to train
  episodes: 200                  # simulated sessions per patient and daily pattern
  seed: 1
