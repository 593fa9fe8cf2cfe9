# yaml-language-server: $schema=../../schemas/policy.schema.json
#
# paper_q_sensing's state and learner, trained on patients whose range of motion falls
# with over-exertion (plans/rom/patients, an assumed model), with the paper-like perception
# error; with the last set's measured range of motion in the state.
# plans/rom/paper_uniform_10_rom.yaml evaluates the pair; docs/model.md, "Range of motion".
kind: policy
name: paper_q_sensing_rom
description: >-
  Paper state and actions, tabular Q-learning, reward Eq. 2, paper-like perception error,
  patients with an assumed ROM decline; with the last set's measured range of motion in the state.
state:
  features:
    - kind: set
    - kind: tolerance
    - kind: avg_reps
      window: 2
      low_pct: 30
      high_pct: 150
      bin_pct: 10
    - kind: last_rom_band        # the ROM measured in the last set: below 100, 100-112, 112+ degrees
      edges: [100.0, 112.0]
actions: {min: -0.7, max: 0.7, step: 0.1}
algorithm:
  kind: q_learning
  steps: 4000000                 # both of the pair: the ROM state has 4x as many states
  gamma: 0.9
  learning_rate: inverse_visits
  min_learning_rate: 0.05
  epsilon: {start: 1.0, end: 0.05, decay_fraction: 0.5}
train:
  plan: ../../plans/paper_uniform_10.yaml
  patients: [../../plans/rom/patients]
  patterns: [../../patients/patterns]
  seed: 0
  perception:                    # the paper-like error, as in paper_q_sensing.yaml
    reps: {miss_rate: 0.02, extra_rate: 0.02}
    pe: {bias: 0.58, sd: 0.6, round: true, unrecognised_rate: 0.0}
