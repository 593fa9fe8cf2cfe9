# yaml-language-server: $schema=../../../schemas/policy.schema.json
# PPO on the tiny plan, briefly (slow tests).
kind: policy
name: tiny_ppo
algorithm:
  kind: ppo
  steps: 2048
  n_steps: 256
  batch_size: 64
  n_epochs: 4
  net_arch: [32]
  observation: one_hot
train:
  plan: tiny_plan.yaml
  seed: 1
