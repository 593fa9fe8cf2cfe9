# yaml-language-server: $schema=../schemas/policy.schema.json
#
# The paper's state (set x tolerance x running-average reps = 18 x 3 x 12 = 648 states)
# and actions (-70% ... +70% of the goal reps in 10% steps), learned with tabular
# Q-learning, which is cheap enough to run for millions of steps inside numba.
kind: policy
name: paper_q
description: Paper state and actions, tabular Q-learning, reward Eq. 2.
state:
  features:
    - kind: set                  # s_set in 1..18
    - kind: tolerance            # low / average / high performer
    - kind: avg_reps             # running average of the last 2 sets, % of goal
      window: 2
      low_pct: 30                # bins 30-39.9%, ..., 140-149.9% (12 bins, clamped)
      high_pct: 150
      bin_pct: 10
actions:
  min: -0.7
  max: 0.7
  step: 0.1                      # 15 actions
algorithm:
  kind: q_learning
  steps: 1000000                 # set-steps (about 55,555 sessions)
  gamma: 0.9
  learning_rate: inverse_visits
  # A floor on the 1/visits step size: without it, early (badly biased) bootstrapped
  # targets are averaged in for ever; measured over training seeds 0-3 at 1M steps:
  # 12.86-13.06 without the floor, 13.23-13.51 with it (docs/learning.md).
  min_learning_rate: 0.05
  epsilon: {start: 1.0, end: 0.05, decay_fraction: 0.5}
train:
  plan: ../plans/paper_uniform_10.yaml
  patients: [../patients]
  patterns: [../patients/patterns]
  seed: 0
