# yaml-language-server: $schema=../schemas/policy.schema.json
#
# Tabular Q-learning on what the robot believes about today, not only what it saw last:
#
#   set              1..18   where in the session (patterns change shape over it)
#   tolerance        3       the profile's exertion tolerance (low / average / high)
#   belief_capacity  32      the posterior mean of this set's expected baseline, % of goal,
#                            in 2.5% bins from 50% to 130% (a quarter rep at 10 reps): the
#                            cohort's declared patterns weighed by how well each explains
#                            every rep counted (censored at the instruction) and every PE
#                            heard so far (docs/model.md, "State")
#   last_capped      2       whether the last set reached its instruction
#   last_pe_band     8       the last PE heard, in the bands of rich_q.yaml
#
# 18 x 3 x 32 x 2 x 8 = 27,648 states x 15 actions. The posterior is updated inside the
# numba training loop after every set (17 hypotheses on the paper's cohort). The discount,
# step-size floor, exploration decay and bin width are the best trial (7 of 8) of
# policies/sweeps/belief_q_sweep.yaml: 15.043 +- 0.005 over training seeds 0-2 on 100
# sessions per cell; results on 500 per cell: docs/learning.md.
kind: policy
name: belief_q
description: >-
  Tabular Q-learning on set, tolerance, the posterior mean of today's capacity over the
  cohort's patterns, whether the last set was capped and the last PE band; paper actions
  and Eq. 2.
state:
  features:
    - kind: set
    - kind: tolerance
    - kind: belief_capacity
      low_pct: 50
      high_pct: 130
      bin_pct: 2.5
    - kind: last_capped
    - kind: last_pe_band
      edges: [1.0, 2.0, 2.9, 3.1, 5.0, 7.0]
actions: {min: -0.7, max: 0.7, step: 0.1}
algorithm:
  kind: q_learning
  steps: 120000000               # 120M set-steps (about 6.7 million sessions)
  gamma: 0.7758474845844487     # found by the sweep (as are the next two)
  learning_rate: inverse_visits
  min_learning_rate: 0.005173398846453988   # a low floor: each state is visited thousands of times
  epsilon: {start: 1.0, end: 0.02, decay_fraction: 0.624701003823685}
train:
  plan: ../plans/paper_uniform_10.yaml
  patients: [../patients]
  patterns: [../patients/patterns]
  seed: 0
