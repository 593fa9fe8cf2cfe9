# yaml-language-server: $schema=../../../schemas/policy.schema.json
# A tiny tabular policy on a richer state than the paper's (tests only).
kind: policy
name: tiny_rich_q
state:
  features:
    - {kind: set}
    - {kind: tolerance}
    - {kind: avg_reps, window: 1}
    - {kind: last_capped}
algorithm:
  kind: q_learning
  steps: 20000
train:
  plan: ../../../plans/paper_uniform_10.yaml
  seed: 2
