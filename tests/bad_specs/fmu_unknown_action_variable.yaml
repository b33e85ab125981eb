# expect: 8:12 actions[1].name: the FMU has no variable `Q3`; the closest names are Q1, Q2
plant:
  kind: fmu
  path: ../../target/fmus/three_tank.fmu
  outcomes: {h1: {variable: y1}, h2: {variable: y2}}
actions:
  - {name: Q1, unit: cm3/s, range: [5, 35]}
  - {name: Q3, unit: cm3/s, range: [5, 35]}
goal:
  - {name: h1, unit: cm, range: [0, 55], tolerance: 0.25}
  - {name: h2, unit: cm, range: [0, 30], tolerance: 0.25}
