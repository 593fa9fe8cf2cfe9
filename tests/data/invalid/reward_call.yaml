# expect: 7:11: terms, item 1, expr: calling 'open' is not allowed
kind: reward
id: sneaky
terms:
  - kind: expression
    name: x
    expr: "open(1)"
