# expect: 5:34 200 is outside the range [0, 150] the FMU declares for `Q2`
plant:
  kind: fmu
  path: ../../target/fmus/three_tank.fmu
  schedule: {Q2: [[0, 20], [100, 200]]}
  outcomes: {h1: {variable: y1}}
actions:
  - {name: Q1, unit: cm3/s, range: [5, 35]}
goal:
  - {name: h1, unit: cm, range: [0, 55], tolerance: 0.25}
