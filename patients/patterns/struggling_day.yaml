# yaml-language-server: $schema=../../schemas/pattern.schema.json
#
# Struggling day: Consistently below goal all session (paper: 'struggling day').
# Shape (ours: the paper gives no numbers; why, see docs/model.md, "Daily patterns"): Flat at 70% of the goal reps for every set.
# Each set's baseline reps = round_half_up(goal reps x multiplier + noise), at least 0,
# where the noise (standard deviation in reps) comes from the patient profile.
kind: pattern
id: struggling_day
title: Struggling day
description: "Consistently below goal all session (paper: 'struggling day'). Flat at 70% of the goal reps for every set."
curve:
  kind: constant
  value: 0.7          # 70% of goal reps, all session
