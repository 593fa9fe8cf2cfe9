# The schedule of the hand-written live logs (tests/test_progress.py): two weeks, Monday,
# Wednesday and Friday; the rest of the course is only there to be a valid course.
kind: course
name: two_weeks
patient: average_performer
patterns: [../../../patients/patterns]
stages: [../../../plans/early_mobility.yaml]
weeks: 2
days: [0, 2, 4]
progression: {sessions: 2, pe_at_most: 4, achieved_at_least_percent: 90}
regression: {pe_at_least: 8, achieved_below_percent: 60}
evaluate: {courses: 1, seed: 0, policy: heuristic}
