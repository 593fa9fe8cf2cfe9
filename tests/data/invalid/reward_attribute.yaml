# expect: 7:11: terms.0.expr: attribute access is not allowed in a reward expression
kind: reward
id: sneaky
terms:
  - kind: expression
    name: x
    expr: "pe.__class__"
