# expect: 7:11: terms, item 1, expr: attribute access is not allowed in a reward expression
kind: reward
id: sneaky
terms:
  - kind: expression
    name: x
    expr: "pe.__class__"
