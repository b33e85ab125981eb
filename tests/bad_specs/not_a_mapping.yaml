# expect: 2:1 expected a mapping of fields
- plant
- actions
