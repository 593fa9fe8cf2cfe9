# yaml-language-server: $schema=../schemas/policy.schema.json
#
# course_q.yaml without the last_session_pe feature: the same state as rich_q, the same
# learner, steps and seed, trained on the same course sessions. It is the baseline that
# shows what seeing the last session's summary changes (docs/courses.md).
kind: policy
name: course_q_blind
description: >-
  course_q without last_session_pe: rich_q's state, trained on the sessions
  of the shoulder course; paper actions and Eq. 2.
state:
  features:
    - kind: set
    - kind: tolerance
    - kind: avg_reps
      window: 1
      low_pct: 30
      high_pct: 150
      bin_pct: 10
    - kind: last_capped
    - kind: last_pe_band
      edges: [1.0, 2.0, 2.9, 3.1, 5.0, 7.0]
actions: {min: -0.7, max: 0.7, step: 0.1}
algorithm:
  kind: q_learning
  steps: 40000000                # 40M set-steps; one patient, so fewer states are reached
  gamma: 0.5
  learning_rate: inverse_visits
  min_learning_rate: 0.05
  epsilon: {start: 1.0, end: 0.05, decay_fraction: 0.5}
train:
  course: ../plans/courses/shoulder_six_weeks.yaml   # the plan: its last stage, strengthening
  seed: 0
