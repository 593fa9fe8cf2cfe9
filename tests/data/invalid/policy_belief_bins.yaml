# expect: 7:7: state.features, item 2: high_pct - low_pct must be a whole number
kind: policy
name: odd_belief_bins
state:
  features:
    - kind: set
    - {kind: belief_capacity, low_pct: 50, high_pct: 130, bin_pct: 7}
