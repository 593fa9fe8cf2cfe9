# yaml-language-server: $schema=../schemas/policy.schema.json
#
# rich_q (set, tolerance, last set's reps, capped, last PE band) trained on what the robot
# would really perceive: the paper-like perception error of policies/paper_q_sensing.yaml.
# rich_q trained with perfect perception reads its "exactly 3" PE band literally, which a
# biased, rounding interpreter seldom reports; this one learns what the heard bands mean.
# Effect on reward: docs/perception.md ("Perception in the loop").
kind: policy
name: rich_q_sensing
description: >-
  Tabular Q-learning on a richer state (set, tolerance, last set's reps, whether the last
  set was capped by the instruction, last reported PE band); paper actions and Eq. 2;
  trained with the paper-like perception error.
state:
  features:
    - kind: set
    - kind: tolerance
    - kind: avg_reps
      window: 1                  # the last set only: its reps, not a blurred average
      low_pct: 30
      high_pct: 150
      bin_pct: 10
    - kind: last_capped
    - kind: last_pe_band
      edges: [1.0, 2.0, 2.9, 3.1, 5.0, 7.0]
actions: {min: -0.7, max: 0.7, step: 0.1}
algorithm:
  kind: q_learning
  steps: 20000000                # 20M set-steps; 10,368 states need many more visits than 648
  gamma: 0.5                     # sessions reward every set; a short horizon learns faster
  learning_rate: inverse_visits
  min_learning_rate: 0.05        # floor: 1/visits alone freezes early, biased bootstraps
  epsilon: {start: 1.0, end: 0.05, decay_fraction: 0.5}
train:
  plan: ../plans/paper_uniform_10.yaml
  patients: [../patients]
  patterns: [../patients/patterns]
  seed: 0
  perception:                    # the paper-like error, as in paper_q_sensing.yaml
    reps: {miss_rate: 0.02, extra_rate: 0.02}
    pe: {bias: 0.58, sd: 0.6, round: true, unrecognised_rate: 0.0}
