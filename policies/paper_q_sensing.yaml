# yaml-language-server: $schema=../schemas/policy.schema.json
#
# paper_q (the paper's state, tabular Q-learning) trained on what the robot would really
# perceive: the paper-like perception error below. The reward still measures what truly
# happened (true reps and PE); only the state the agent learns from is perceived.
# Effect on reward, against paper_q trained with perfect perception: docs/perception.md.
kind: policy
name: paper_q_sensing
description: >-
  Paper state and actions, tabular Q-learning, reward Eq. 2, trained with the paper-like
  perception error (rep miscounts, GPT-4-like exertion-score bias and spread).
state:
  features:
    - kind: set
    - kind: tolerance
    - kind: avg_reps
      window: 2
      low_pct: 30
      high_pct: 150
      bin_pct: 10
actions: {min: -0.7, max: 0.7, step: 0.1}
algorithm:
  kind: q_learning
  steps: 1000000
  gamma: 0.9
  learning_rate: inverse_visits
  min_learning_rate: 0.05
  epsilon: {start: 1.0, end: 0.05, decay_fraction: 0.5}
train:
  plan: ../plans/paper_uniform_10.yaml
  patients: [../patients]
  patterns: [../patients/patterns]
  seed: 0
  # The paper-like perception error (docs/perception.md, "Perception in the loop").
  perception:
    reps:
      miss_rate: 0.02            # assumed: the paper reports the IMU counter reliable, no figure
      extra_rate: 0.02           # assumed: a knock or partial rep counted in 1 set in 50
    pe:
      bias: 0.58                 # GPT-4 rated 3.64 on average, the expert 3.06
      sd: 0.6                    # gives 93.7% within +-1 (paper: 94%) and 41% exact (48%)
      round: true                # the interpreter answers whole Borg scores
      unrecognised_rate: 0.0     # the paper does not report unscored answers
