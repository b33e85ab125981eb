# expect: 2:15 unknown variant `dc_motor`
plant: {kind: dc_motor}
actions:
  - {name: resistance, range: [0, 1]}
goal:
  - {name: I_load, unit: A, range: [0, 16], tolerance: 0.02}
