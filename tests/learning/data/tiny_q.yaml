# yaml-language-server: $schema=../../../schemas/policy.schema.json
# Tabular Q-learning on the tiny plan, myopic (gamma 0): Q converges to each action's reward.
kind: policy
name: tiny_q
state:
  features:
    - kind: set
    - kind: tolerance
    - kind: avg_reps
actions: {min: -0.7, max: 0.7, step: 0.1}
algorithm:
  kind: q_learning
  steps: 20000
  gamma: 0.0
  learning_rate: inverse_visits
  epsilon: {start: 1.0, end: 0.0, decay_fraction: 0.5}
train:
  plan: tiny_plan.yaml
  seed: 3
