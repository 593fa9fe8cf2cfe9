# yaml-language-server: $schema=../../schemas/exercise_catalogue.schema.json
#
# A clinic's own exercises, next to its plans: every plan in plans/ (or below it) can name
# them by id, as it names the shipped ones (perception/exercises.yaml). Only the fields
# that differ from the defaults need be written; see docs/exercises.md.
kind: exercise_catalogue
id: clinic_shoulder
title: Our clinic's shoulder exercises
description: >-
  Exercises this clinic prescribes beyond the shipped seven, declared here so that plans
  can name them without any change to physio.
exercises:
  scaption:
    title: Scaption (elevation in the scapular plane)
    name: arm scaption  # "Do 8 reps of assistive scaption with your right arm."
    demonstration: "{arm} {lift} in the scapular plane, 30° in front of the side, thumb up, 0° → 90° → 140°, elbow straight, then {lower}"
    animation: abduction  # the front view shows it best
    rom: {low: 60.0, high: 140.0}
    sensor: upper_arm
    rest: limb_down  # the arm rises against gravity, as in abduction
    peaks:
      min_prominence: 20.0  # degrees: as abduction, a lift through 60-140 degrees
