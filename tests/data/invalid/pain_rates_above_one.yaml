# expect: mentioned_rate + strong_rate is the chance an answer reports pain: at most 1, got 0.6 + 0.5
kind: patient
id: sore_performer
title: Sore performer
tolerance: average
pe:
  under_1rep: 1.8
  over_1rep: 5.5
  saturation_reps: 5
  optimal: 3.0
pain:
  mentioned_rate: 0.6
  strong_rate: 0.5
