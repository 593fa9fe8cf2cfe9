# yaml-language-server: $schema=../schemas/policy.schema.json
#
# The paper's agent: PPO on the paper's state and actions, 100,000 timesteps
# (5,555 sessions). The paper reports an average episode reward of 13.8 of 18.
kind: policy
name: paper_ppo
description: Paper state and actions, PPO for 100k timesteps, reward Eq. 2.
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
  kind: ppo
  steps: 100000                  # paper: 100,000 timesteps
  learning_rate: 0.0003
  n_steps: 2048
  batch_size: 64
  n_epochs: 10
  gamma: 0.99
  observation: one_hot
train:
  plan: ../plans/paper_uniform_10.yaml
  patients: [../patients]
  patterns: [../patients/patterns]
  seed: 0
