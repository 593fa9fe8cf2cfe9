# yaml-language-server: $schema=../../schemas/course.schema.json
#
# Six weeks of shoulder rehabilitation for an average performer, three sessions a week:
# early mobility (assistive, then active) until two sessions in a row are completed at
# moderate exertion or less, then strengthening (active, then resistive); back to early
# mobility after a session at very hard exertion or a drop in reps.
kind: course
name: shoulder_six_weeks
title: Six weeks of shoulder rehabilitation, three sessions a week
description: >-
  An average performer's course: the early-mobility plan until two consecutive sessions
  are completed at mean PE 4 or less with at least 90% of the instructed reps, then the
  strengthening plan. Fatigue carries over from the day before; capacity grows 3% a week;
  one session in ten is missed.
patient: average_performer
patterns: [../../patients/patterns]     # one daily pattern drawn for each session
stages: [../early_mobility.yaml, ../strengthening.yaml]
start_stage: 1
weeks: 6
days: [0, 2, 4]                          # Monday, Wednesday, Friday
progression: {sessions: 2, pe_at_most: 4, achieved_at_least_percent: 90}
regression: {pe_at_least: 8, achieved_below_percent: 60}
fatigue: {within_days: 2, carry: 0.1}    # Mon->Wed and Wed->Fri carry fatigue; Fri->Mon does not
gain_per_week: 0.03
missed_rate: 0.1
evaluate:
  courses: 200
  seed: 0
  policy: heuristic
