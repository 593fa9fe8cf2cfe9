# expect: 2:7: kind: unknown document kind 'plna'
kind: plna
name: x
