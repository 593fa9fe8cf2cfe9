# expect: 2:1: -: expected a YAML mapping with a 'kind:' field
- 1
- 2
