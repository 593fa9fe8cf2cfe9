# yaml-language-server: $schema=../../schemas/pattern.schema.json
#
# Linear increase: Improving over time (paper: 'linear increase').
# Shape (ours: the paper gives no numbers; why, see docs/model.md, "Daily patterns"): From 90% of the goal at set 1 up to 120% at the last set.
# Each set's baseline reps = round_half_up(goal reps x multiplier + noise), at least 0,
# where the noise (standard deviation in reps) comes from the patient profile.
kind: pattern
id: linear_increase
title: Linear increase
description: "Improving over time (paper: 'linear increase'). From 90% of the goal at set 1 up to 120% at the last set."
curve:
  kind: linear
  start: 0.9
  end: 1.2
