# expect: 4:12 `R` must be above 0, found 0
plant:
  kind: dc-motor
  set: {R: 0}
actions:
  - {name: resistance, range: [0, 1]}
goal:
  - {name: I_load, unit: A, range: [0, 16], tolerance: 0.02}
