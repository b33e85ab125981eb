# expect: 5:9 no variable `leek1`; the closest names are leak1
plant:
  kind: fmu
  path: ../../target/fmus/three_tank.fmu
  set: {leek1: 0.1}
  outcomes: {h1: {variable: y1}, h2: {variable: y2}}
actions:
  - {name: Q1, unit: cm3/s, range: [5, 35]}
  - {name: Q2, unit: cm3/s, range: [5, 35]}
goal:
  - {name: h1, unit: cm, range: [0, 55], tolerance: 0.25}
  - {name: h2, unit: cm, range: [0, 30], tolerance: 0.25}
