# yaml-language-server: $schema=../schemas/exercise_catalogue.schema.json
#
# The exercises a plan can name, by id: what the robot calls each and how its arm
# demonstrates it (placeholders {arm}, {elbow}, {lift}, {lower} follow the plan's side), the
# on-screen animation, the range of motion a full repetition covers, and how the robot
# counts repetitions from the two x-IMU3 IMUs (upper arm and wrist) and measures their range
# of motion. A clinician adds exercises in a catalogue of their own (docs/exercises.md).
# Repetitions are peaks of the rotation angle (the gyroscope integrated over time) about the
# exercise's dominant axis; "auto" finds that axis as the first principal component of the
# gyroscope, so the count does not depend on how the sensor was strapped on. "rest" says which end of the movement is the rest (see
# docs/exercises.md). This file spells out the built-in default (physio reps uses it without
# --catalogue).
kind: exercise_catalogue
id: upper_limb
title: Shoulder exercises (the SPAR study's seven)
description: >-
  Repetitions are counted as peaks of the rotation angle about each exercise's dominant
  axis, from the x-IMU3 on the upper arm (abduction, flexion, pendulum) or the wrist
  (rotations, rows); the range of motion of each repetition is measured on the sensor's
  orientation.
# Device folders whose names do not say "upper arm" or "wrist" are matched by serial here,
# e.g.  673B204B: upper_arm
devices: {}
exercises:
  abduction:
    title: Shoulder abduction
    name: arm abduction  # what the robot calls it ("Do 8 reps of active abduction ...")
    demonstration: "{arm} {lift} sideways 0° → 90° → 150°, elbow straight, then {lower}"
    animation: abduction  # the on-screen stick figure
    rom: {low: 60.0, high: 150.0}  # degrees a full repetition covers
    sensor: upper_arm
    signal: gyroscope
    axis: auto
    counting: peaks
    rest: limb_down  # the arm rises against gravity: its lowest elevation is the rest
    filter:
      lowpass_hz: 2.0      # arm exercises move below ~1.5 Hz; tremor and rattle above
      order: 4
    peaks:
      min_prominence: 20.0   # degrees: a smaller turn is fidgeting, not a repetition
      partial_fraction: 0.5  # below half the typical repetition's range: a partial rep
      min_distance_s: 0.8
      min_rep_duration_s: 0.5
      max_rep_duration_s: 20.0
    drift:
      remove_bias: true
      highpass_hz: 0.03
  flexion:
    title: Shoulder flexion
    name: arm flexion
    demonstration: "{arm} {lift} forward 0° → 90° → 160°, elbow straight, then {lower}"
    animation: flexion
    rom: {low: 60.0, high: 160.0}
    sensor: upper_arm
    signal: gyroscope
    axis: auto
    counting: peaks
    rest: limb_down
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
    name: arm rotation
    demonstration: "{elbow} bent 90° at the side, forearm turns out 0° → 45° → 80° and back"
    animation: rotation
    rom: {low: 30.0, high: 80.0}
    sensor: wrist
    signal: gyroscope
    axis: auto
    counting: peaks
    rest: edges  # the forearm turns through a smaller arc (30-90 degrees)
    filter:
      lowpass_hz: 2.0
      order: 4
    peaks:
      min_prominence: 12.0
      partial_fraction: 0.5
      min_distance_s: 0.8
      min_rep_duration_s: 0.5
      max_rep_duration_s: 20.0
    drift:
      remove_bias: true
      highpass_hz: 0.03
  internal_rotation:
    title: Shoulder internal rotation
    name: arm internal rotation
    demonstration: "{elbow} bent 90° at the side, forearm turns in across the body 0° → 45° → 80° and back"
    animation: internal_rotation
    rom: {low: 30.0, high: 80.0}
    sensor: wrist
    signal: gyroscope
    axis: auto
    counting: peaks
    rest: edges
    filter:
      lowpass_hz: 2.0
      order: 4
    peaks:
      min_prominence: 12.0
      partial_fraction: 0.5
      min_distance_s: 0.8
      min_rep_duration_s: 0.5
      max_rep_duration_s: 20.0
    drift:
      remove_bias: true
      highpass_hz: 0.03
  pendulum:
    title: Pendulum (Codman) circles
    name: pendulum circles
    demonstration: "leaning forward, the {arm} hangs loose and swings in small circles"
    animation: pendulum
    rom: {low: 20.0, high: 50.0}
    sensor: upper_arm
    signal: gyroscope
    axis: auto
    counting: revolutions  # one turn of the circle is one repetition
    rest: edges
    filter:
      lowpass_hz: 2.0
      order: 4
    peaks:
      min_prominence: 8.0
      partial_fraction: 0.5
      min_distance_s: 0.8
      min_rep_duration_s: 0.5
      max_rep_duration_s: 20.0
    drift:
      remove_bias: true
      highpass_hz: 0.03
  trap_row:
    title: Lower trapezius row
    name: lower trapezius row
    demonstration: "{elbow} draws back and down along the side, shoulder blade down and back, then reaches forward again"
    animation: row
    rom: {low: 40.0, high: 90.0}
    sensor: wrist
    signal: gyroscope
    axis: auto
    counting: peaks
    rest: edges  # a pull turns the wrist little (15-60 degrees)
    filter:
      lowpass_hz: 2.0
      order: 4
    peaks:
      min_prominence: 8.0
      partial_fraction: 0.5
      min_distance_s: 0.8
      min_rep_duration_s: 0.5
      max_rep_duration_s: 20.0
    drift:
      remove_bias: true
      highpass_hz: 0.03
  bent_over_row:
    title: Bent-over row
    name: bent-over row
    demonstration: "bent forward, {elbow} pulls up towards the ribs, then the arm lowers straight again"
    animation: row
    rom: {low: 40.0, high: 90.0}
    sensor: wrist
    signal: gyroscope
    axis: auto
    counting: peaks
    rest: edges
    filter:
      lowpass_hz: 2.0
      order: 4
    peaks:
      min_prominence: 8.0
      partial_fraction: 0.5
      min_distance_s: 0.8
      min_rep_duration_s: 0.5
      max_rep_duration_s: 20.0
    drift:
      remove_bias: true
      highpass_hz: 0.03
