# expect: 6:59: state.features, item 1, knots: unknown field
kind: policy
name: bad_belief_key
state:
  features:
    - {kind: belief_capacity, low_pct: 50, high_pct: 130, knots: 7}
