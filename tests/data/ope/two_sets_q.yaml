# The paper's state and actions on the two-set plan, rewarded by what a live session
# logs (counted.yaml): tests/test_ope_cli.py learns it from the hand-written live logs.
kind: policy
name: two_sets_q
reward: counted.yaml
state:
  features:
    - kind: set
    - kind: tolerance
    - {kind: avg_reps, window: 2, low_pct: 30, high_pct: 150, bin_pct: 10}
actions: {min: -0.7, max: 0.7, step: 0.1}
algorithm: {kind: q_learning, steps: 1000}
train:
  plan: two_sets.yaml
  patients: [../../../patients]
  patterns: [../../../patients/patterns/linear.yaml]
  seed: 0
