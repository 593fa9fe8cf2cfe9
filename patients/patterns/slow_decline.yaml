# yaml-language-server: $schema=../../schemas/pattern.schema.json
#
# Slow decline: Gradual fatigue over the session (paper: 'slow decline').
# Shape (ours: the paper gives no numbers; why, see docs/model.md, "Daily patterns"): From 100% of the goal at set 1 down to 70% at the last set.
# Each set's baseline reps = round_half_up(goal reps x multiplier + noise), at least 0,
# where the noise (standard deviation in reps) comes from the patient profile.
kind: pattern
id: slow_decline
title: Slow decline
description: "Gradual fatigue over the session (paper: 'slow decline'). From 100% of the goal at set 1 down to 70% at the last set."
curve:
  kind: linear
  start: 1.0          # at goal in set 1
  end: 0.7            # 70% of goal by the last set
