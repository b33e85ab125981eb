# expect: 6:62 plant.outcomes.h1.window[1]: 1200 s is outside the run
plant:
  kind: fmu
  path: ../../target/fmus/three_tank.fmu
  stop_time: 1000
  outcomes: {h1: {variable: y1, feature: mean, window: [900, 1200]}, h2: {variable: y2}}
actions:
  - {name: Q1, unit: cm3/s, range: [5, 35]}
  - {name: Q2, unit: cm3/s, range: [5, 35]}
goal:
  - {name: h1, unit: cm, range: [0, 55], tolerance: 0.25}
  - {name: h2, unit: cm, range: [0, 30], tolerance: 0.25}
