# yaml-language-server: $schema=../../../schemas/policy.schema.json
# A tiny tabular policy trained in a fraction of a second (tests only).
kind: policy
name: tiny_q
algorithm:
  kind: q_learning
  steps: 20000
train:
  seed: 1
