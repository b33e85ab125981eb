# expect: 5:30 the step at 0.2 s comes before the one above it
plant:
  kind: dc-motor
  schedule:
    U: [[0, 24], [0.5, 60], [0.2, 0]]
actions:
  - {name: resistance, range: [0, 1]}
goal:
  - {name: I_load, unit: A, range: [0, 16], tolerance: 0.02}
