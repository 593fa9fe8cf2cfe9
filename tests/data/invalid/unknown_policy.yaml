# expect: 23:21: evaluate.policies, item 2: 'clever' is neither a built-in policy
# yaml-language-server: $schema=../schemas/plan.schema.json
#
# The paper's evaluation plan: 10 goal reps for each of the 18 sets ("To simplify
# visualization, we use an exercise plan of 10 repetitions for each of the 18 sets").
# Results are averaged over 500 simulated sessions per (tolerance x pattern) pair.
kind: plan
name: paper_uniform_10
title: Paper evaluation plan, 10 reps x 18 sets
description: >-
  Standardized upper-limb session (two phases of abduction, flexion and external
  rotation blocks, three sets each) with 10 goal reps in every set, as used for the
  paper's results figures.
ability: 2                       # abilities 1-3 do assistive then active
phases: [assistive, active]
blocks: [abduction, flexion, rotation]
sets_per_block: 3                # 2 phases x 3 blocks x 3 sets = 18 sets
goal_reps: 10
feedback: after_block            # "How did you find that exercise?" after each block
evaluate:
  patients: [../../../patients]        # the three Table I tolerance groups
  patterns: [../../../patients/patterns]   # the six daily performance patterns
  policies: [fixed, clever]
  episodes: 500                  # paper: 500 sessions per profile combination
  seed: 0
