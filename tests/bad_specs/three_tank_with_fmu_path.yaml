# expect: 4:3 `path` is a field of `kind: fmu`, not of `kind: three-tank`
plant:
  kind: three-tank
  path: ../../target/fmus/three_tank.fmu
actions:
  - {name: leak1, range: [0, 0.5]}
goal:
  - {name: y1_both, unit: cm, range: [0, 67], tolerance: 0.2}
