# A reward over what a live session logs (the robot's count, the goal and the heard PE):
# tests/test_ope_cli.py computes a hand-written live log's rewards by it.
kind: reward
id: counted
description: Reps counted against the goal, and the heard PE near 3.
terms:
  - kind: expression
    name: counted
    weight: 1.0
    expr: "achieved / goal"
  - {kind: pe_deviation, name: feedback, weight: 0.2, target: 3.0}
clip: [-1.0, 1.0]
