# expect: 5:3 plant.links: unknown field `links`, expected one of `kind`, `path`
plant:
  kind: fmu
  path: ../../target/fmus/three_tank.fmu
  links: [1.0, 0.5]
  outcomes: {h1: {variable: y1}, h2: {variable: y2}}
actions:
  - {name: Q1, unit: cm3/s, range: [5, 35]}
  - {name: Q2, unit: cm3/s, range: [5, 35]}
goal:
  - {name: h1, unit: cm, range: [0, 55], tolerance: 0.25}
  - {name: h2, unit: cm, range: [0, 30], tolerance: 0.25}
