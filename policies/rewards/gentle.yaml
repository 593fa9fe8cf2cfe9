# yaml-language-server: $schema=../../schemas/reward.schema.json
#
# An example of a researcher-declared reward: Eq. 2 plus an expression term that
# penalises instructing more reps than the plan's goal when the patient reported high
# exertion. Expressions may use achieved, baseline, instructed, goal, pe, action, set,
# n_sets, optimal_pe and abs/min/max/sqrt/exp/log/clip.
kind: reward
id: gentle
description: Eq. 2, plus a penalty for over-exertion beyond PE 6.
terms:
  - {kind: reps_ratio, name: reps, weight: 0.8, power: 2}
  - {kind: pe_deviation, name: feedback, weight: 0.2, target: 3.0}
  - kind: expression
    name: overexertion
    weight: 0.1
    expr: "-max(pe - 6, 0) / 4"
clip: [-1.0, 1.0]
