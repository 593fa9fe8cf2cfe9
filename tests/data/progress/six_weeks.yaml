# A simulated six-week course for tests/test_progress.py: one patient, three sessions a
# week (18 scheduled), one in five missed, the strengthening plan asked after every set (whose limits end a block
# at a heard PE of 8) for a low performer, so that sessions are missed and blocks stopped.
kind: course
name: six_weeks
patient: low_performer
patterns: [../../../patients/patterns]
stages: [strengthening_every_set.yaml]
weeks: 6
days: [0, 2, 4]
progression: {sessions: 2, pe_at_most: 4, achieved_at_least_percent: 90}
regression: {pe_at_least: 8, achieved_below_percent: 60}
fatigue: {within_days: 2, carry: 0.1}
gain_per_week: 0.03
missed_rate: 0.2
evaluate: {courses: 1, seed: 0, policy: heuristic}
