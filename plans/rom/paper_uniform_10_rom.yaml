# yaml-language-server: $schema=../../schemas/plan.schema.json
#
# What measuring the range of motion (ROM) adds: plans/paper_uniform_10.yaml with patients
# whose ROM falls with over-exertion (plans/rom/patients: the model's assumed default decline),
# evaluated with the paper-like perception error. The same tabular Q-learning is trained
# with and without the last_rom_band state feature on the same patients and perception;
# the difference is what the ROM measured in every set tells the robot beyond the reps it
# counts and the exertion it hears after each block. The benefit follows from the assumed
# ROM model, not from a measurement of patients (docs/model.md, "Range of motion").
kind: plan
name: paper_uniform_10_rom
title: Paper evaluation plan, patients with an assumed ROM decline, paper-like perception
description: >-
  Standardized upper-limb session (two phases of abduction, flexion and external
  rotation blocks, three sets each) with 10 goal reps in every set; the patients' range
  of motion falls with over-exertion (assumed model) and is measured every set.
ability: 2                       # abilities 1-3 do assistive then active
phases: [assistive, active]
blocks: [abduction, flexion, rotation]
sets_per_block: 3                # 2 phases x 3 blocks x 3 sets = 18 sets
goal_reps: 10
feedback: after_block            # "How did you find that exercise?" after each block
evaluate:
  patients: [patients]        # the three Table I groups, with the ROM decline
  patterns: [../../patients/patterns]   # the six daily performance patterns
  policies:
    - fixed
    - heuristic
    - oracle
    - ../../policies/rom/paper_q_sensing_no_rom.yaml
    - ../../policies/rom/paper_q_sensing_rom.yaml
  episodes: 500
  seed: 0
  perception:
    reps: {miss_rate: 0.02, extra_rate: 0.02}
    pe: {bias: 0.58, sd: 0.6, round: true, unrecognised_rate: 0.0}
