# Limits written as a clinician might mean something else (issue 25, item 2): 25 meant as
# 25%, a decrease larger than the rep range, max_reps below a goal of 10, min_reps above
# a goal of 4, and an exertion stop that can never end the session.
kind: plan
name: meant_otherwise
ability: 5
phases: [active, resistive]
goal_reps: {abduction: 10, flexion: 8, rotation: 4}
feedback: after_block
safety:
  min_reps: 5
  max_reps: 9
  max_increase: 25
  max_decrease: 6
  stop_if_pe_at_least: 8
  max_sets_at_high_pe: {pe_at_least: 8, sets: 6}
  ease_off_after: {below_percent: 60, sets: 18}
evaluate:
  patients: [average_performer]
  patterns: [linear]
