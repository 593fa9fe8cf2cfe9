# yaml-language-server: $schema=../../schemas/robot.schema.json
# The motion table of PAL Robotics' ARI for the paper's exercises: the play_motion name the
# robot plays for each animation of a session (physio serve --robot plans/robots/ari.yaml).
# The names follow ARI's motion naming; an integrator replaces them with the motions
# installed on their robot.
kind: robot
name: ari
title: PAL Robotics ARI
motions:
  abduction-assistive-right: physio_abduction_assistive_right
  abduction-assistive-left: physio_abduction_assistive_left
  abduction-assistive-both: physio_abduction_assistive_both
  abduction-active-right: physio_abduction_active_right
  abduction-active-left: physio_abduction_active_left
  abduction-active-both: physio_abduction_active_both
  abduction-resistive-right: physio_abduction_resistive_right
  abduction-resistive-left: physio_abduction_resistive_left
  abduction-resistive-both: physio_abduction_resistive_both
  flexion-assistive-right: physio_flexion_assistive_right
  flexion-assistive-left: physio_flexion_assistive_left
  flexion-assistive-both: physio_flexion_assistive_both
  flexion-active-right: physio_flexion_active_right
  flexion-active-left: physio_flexion_active_left
  flexion-active-both: physio_flexion_active_both
  flexion-resistive-right: physio_flexion_resistive_right
  flexion-resistive-left: physio_flexion_resistive_left
  flexion-resistive-both: physio_flexion_resistive_both
  rotation-assistive-right: physio_rotation_assistive_right
  rotation-assistive-left: physio_rotation_assistive_left
  rotation-assistive-both: physio_rotation_assistive_both
  rotation-active-right: physio_rotation_active_right
  rotation-active-left: physio_rotation_active_left
  rotation-active-both: physio_rotation_active_both
  rotation-resistive-right: physio_rotation_resistive_right
  rotation-resistive-left: physio_rotation_resistive_left
  rotation-resistive-both: physio_rotation_resistive_both
