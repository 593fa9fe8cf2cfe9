# yaml-language-server: $schema=../schemas/exercise_catalogue.schema.json
#
# How the robot counts repetitions of each exercise from the two x-IMU3 IMUs (upper arm and
# wrist). Repetitions are peaks of the rotation angle (the gyroscope integrated over time)
# about the exercise's dominant axis; "auto" finds that axis as the first principal component
# of the gyroscope, so the count does not depend on how the sensor was strapped on.
# This file spells out the built-in default (physio reps uses it without --catalogue).
kind: exercise_catalogue
id: upper_limb
title: Standardised upper-limb session (abduction, flexion, external rotation)
description: >-
  Repetitions are counted as peaks of the rotation angle about each exercise's dominant
  axis, from the x-IMU3 on the upper arm (abduction, flexion) or the wrist (external
  rotation).
# Device folders whose names do not say "upper arm" or "wrist" are matched by serial here,
# e.g.  673B204B: upper_arm
devices: {}
exercises:
  abduction:
    title: Shoulder abduction
    sensor: upper_arm
    signal: gyroscope
    axis: auto
    filter:
      lowpass_hz: 2.0        # arm exercises move below ~1.5 Hz; tremor and rattle above
      order: 4
    peaks:
      min_prominence: 20.0   # degrees: a smaller lift is fidgeting, not a repetition
      partial_fraction: 0.5  # below half the median repetition's range: a partial rep
      min_distance_s: 0.8
      min_rep_duration_s: 0.5
      max_rep_duration_s: 20.0
    drift:
      remove_bias: true
      highpass_hz: 0.03
  flexion:
    title: Shoulder flexion
    sensor: upper_arm
    signal: gyroscope
    axis: auto
    filter:
      lowpass_hz: 2.0
      order: 4
    peaks:
      min_prominence: 20.0
      partial_fraction: 0.5
      min_distance_s: 0.8
      min_rep_duration_s: 0.5
      max_rep_duration_s: 20.0
    drift:
      remove_bias: true
      highpass_hz: 0.03
  rotation:
    title: Shoulder external rotation
    sensor: wrist
    signal: gyroscope
    axis: auto
    filter:
      lowpass_hz: 2.0
      order: 4
    peaks:
      min_prominence: 12.0   # external rotation turns through a smaller arc (30-90 degrees)
      partial_fraction: 0.5
      min_distance_s: 0.8
      min_rep_duration_s: 0.5
      max_rep_duration_s: 20.0
    drift:
      remove_bias: true
      highpass_hz: 0.03
