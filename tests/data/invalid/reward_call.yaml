# expect: 7:11: terms.0.expr: calling 'open' is not allowed
kind: reward
id: sneaky
terms:
  - kind: expression
    name: x
    expr: "open(1)"
