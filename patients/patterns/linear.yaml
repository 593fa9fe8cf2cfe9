# yaml-language-server: $schema=../../schemas/pattern.schema.json
#
# Linear: Steady performance close to the goal (paper: 'linear').
# Shape (ours: the paper gives no numbers; why, see docs/model.md, "Daily patterns"): At the goal reps (100%) for every set.
# Each set's baseline reps = round_half_up(goal reps x multiplier + noise), at least 0,
# where the noise (standard deviation in reps) comes from the patient profile.
kind: pattern
id: linear
title: Linear
description: "Steady performance close to the goal (paper: 'linear'). At the goal reps (100%) for every set."
curve:
  kind: constant
  value: 1.0
