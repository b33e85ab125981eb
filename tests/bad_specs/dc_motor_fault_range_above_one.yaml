# expect: 4:31 [0, 2] leaves the magnitudes [0, 1] of fault `resistance`
plant: {kind: dc-motor}
actions:
  - {name: resistance, range: [0, 2]}
goal:
  - {name: I_load, unit: A, range: [0, 16], tolerance: 0.02}
