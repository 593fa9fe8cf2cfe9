# yaml-language-server: $schema=../../schemas/pattern.schema.json
#
# Good day: Above average all session (paper: 'good day').
# Shape (ours: the paper gives no numbers; why, see docs/model.md, "Daily patterns"): Flat at 120% of the goal reps.
# Each set's baseline reps = round_half_up(goal reps x multiplier + noise), at least 0,
# where the noise (standard deviation in reps) comes from the patient profile.
kind: pattern
id: good_day
title: Good day
description: "Above average all session (paper: 'good day'). Flat at 120% of the goal reps."
curve:
  kind: constant
  value: 1.2
