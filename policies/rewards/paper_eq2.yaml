# yaml-language-server: $schema=../../schemas/reward.schema.json
#
# The paper's reward (Eq. 2), the default everywhere:
#   R = w1 * (achieved / baseline)^2 + w2 * (1 - (PE - 3)^2 / alpha), clipped to [-1, 1]
# with w1 = 0.8, w2 = 0.2 and alpha = 2 for PE < 2, 3 for 2 <= PE <= 8, 2 for PE > 8
# (the paper leaves 2 <= PE < 3 unstated; we use 3 there).
kind: reward
id: paper_eq2
description: Reps achieved relative to capacity, and PE kept near a moderate 3.
terms:
  - kind: reps_ratio
    name: reps
    weight: 0.8                  # w1
    power: 2
  - kind: pe_deviation
    name: feedback
    weight: 0.2                  # w2
    target: 3.0                  # the ideal PE, "moderate"
    bands:
      - {below: 2.0, alpha: 2.0}
      - {at_most: 8.0, alpha: 3.0}
      - {alpha: 2.0}             # PE above 8
clip: [-1.0, 1.0]
