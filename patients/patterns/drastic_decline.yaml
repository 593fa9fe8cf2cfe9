# yaml-language-server: $schema=../../schemas/pattern.schema.json
#
# Drastic decline: A sudden drop in performance part-way through (paper: 'drastic decline').
# Shape (ours: the paper gives no numbers; why, see docs/model.md, "Daily patterns"): At goal until a set drawn uniformly from 4-15, then 60% of goal from that set on.
# Each set's baseline reps = round_half_up(goal reps x multiplier + noise), at least 0,
# where the noise (standard deviation in reps) comes from the patient profile.
kind: pattern
id: drastic_decline
title: Drastic decline
description: "A sudden drop in performance part-way through (paper: 'drastic decline'). At goal until a set drawn uniformly from 4-15, then 60% of goal from that set on."
curve:
  kind: drop
  before: 1.0         # at goal before the drop
  after: 0.6          # 60% of goal from the drop on
  at_set:             # the drop set is drawn per session, uniformly from 4..15
    low: 4
    high: 15
