# yaml-language-server: $schema=../schemas/policy.schema.json
#
# A richer declared state for tabular Q-learning: what the robot actually perceives after
# each set, not only the paper's running average.
#
#   set          1..18      where in the session (patterns change shape over it)
#   tolerance    3          the profile's exertion tolerance (low / average / high)
#   avg_reps     12 bins    reps achieved in the LAST set (window 1), % of goal, 10% bins:
#                           with 10 goal reps one bin is one rep
#   last_capped  2          did the patient do every instructed rep last set? If not, the
#                           achieved reps ARE the day's baseline; if so, the baseline is at
#                           least the instruction (the paper's state cannot tell these apart)
#   last_pe_band 8          the last PE answer (asked after each block): none yet, < 1,
#                           1-2, 2-2.9, exactly 3 (the instruction matched), 3.1-5, 5-7,
#                           >= 7 (Borg CR10). With the tolerance known, the band tells how
#                           many reps over or under the block's last instruction was
#
# 18 x 3 x 12 x 2 x 8 = 10,368 states x 15 actions: a Q-table of 155,520 entries, learned
# in 20 million set-steps (about 1.1 million sessions) inside numba in about 4 seconds.
# Measured results against the paper's state, belief and oracle: docs/learning.md.
kind: policy
name: rich_q
description: >-
  Tabular Q-learning on a richer state (set, tolerance, last set's reps, whether the last
  set was capped by the instruction, last reported PE band); paper actions and Eq. 2.
state:
  features:
    - kind: set
    - kind: tolerance
    - kind: avg_reps
      window: 1                  # the last set only: its reps, not a blurred average
      low_pct: 30
      high_pct: 150
      bin_pct: 10
    - kind: last_capped
    - kind: last_pe_band
      edges: [1.0, 2.0, 2.9, 3.1, 5.0, 7.0]
actions: {min: -0.7, max: 0.7, step: 0.1}
algorithm:
  kind: q_learning
  steps: 20000000                # 20M set-steps; 10,368 states need many more visits than 648
  gamma: 0.5                     # sessions reward every set; a short horizon learns faster
  learning_rate: inverse_visits
  min_learning_rate: 0.05        # floor: 1/visits alone freezes early, biased bootstraps
  epsilon: {start: 1.0, end: 0.05, decay_fraction: 0.5}
train:
  plan: ../plans/paper_uniform_10.yaml
  patients: [../patients]
  patterns: [../patients/patterns]
  seed: 0
