# expect: 2:1 invalid type: sequence, expected struct RawSpec
- plant
- actions
