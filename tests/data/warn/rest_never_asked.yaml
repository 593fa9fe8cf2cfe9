# A rest length with no rule that rests (issue 25, item 2), and percentages that hold a
# set of the plan's own goal still.
kind: plan
name: rest_never_asked
ability: 2
phases: [assistive, active]
goal_reps: 3
feedback: after_set
safety:
  max_increase: "30%"
  max_decrease: "40%"
  rest_seconds: 90
evaluate:
  patients: [average_performer]
  patterns: [linear]
