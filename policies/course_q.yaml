# yaml-language-server: $schema=../schemas/policy.schema.json
#
# rich_q's state plus what the robot carries from the patient's last session, trained on
# the sessions of a course (plans/courses/shoulder_six_weeks.yaml) rather than on single
# sessions of a fresh day:
#
#   set, tolerance, avg_reps (window 1), last_capped, last_pe_band   as in rich_q.yaml
#   last_session_pe  5   the mean PE the robot heard in the last attended session: none
#                        (the first session), < 2.25, 2.25-2.6, 2.6-2.95, >= 2.95 (the
#                        quartiles of what the heuristic hears in this course's
#                        strengthening sessions)
#
# train.course: each training episode is one of the course's attended sessions as the
# heuristic plays it at the training seed (200 courses), played on the strengthening plan
# (the course's last stage, where patients spend most sessions): that day's pattern, its
# capacity scale (3% a week gained, fatigue carried from a session two days before) and
# the mean PE heard in the session before. 10,368 x 5 = 51,840 states x 15 actions.
# policies/course_q_blind.yaml is the same without last_session_pe; the comparison of
# the two on the course is in docs/courses.md.
kind: policy
name: course_q
description: >-
  Tabular Q-learning on rich_q's state plus the band of the last session's mean heard PE,
  trained on the sessions of the shoulder course (strengthening plan); paper actions, Eq. 2.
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
    - kind: last_session_pe
      edges: [2.25, 2.6, 2.95]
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
