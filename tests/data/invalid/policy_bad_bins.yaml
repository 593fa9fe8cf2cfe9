# expect: 6:7: state.features, item 1: high_pct - low_pct must be a whole number
kind: policy
name: odd_bins
state:
  features:
    - {kind: avg_reps, low_pct: 30, high_pct: 145, bin_pct: 10}
