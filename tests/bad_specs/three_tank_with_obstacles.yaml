# expect: 4:3 `obstacles` is a field of `kind: arm`, not of `kind: three-tank`
plant:
  kind: three-tank
  obstacles: [{center: [1.2, 0.6], radius: 0.3}]
actions:
  - {name: leak1, range: [0, 0.5]}
goal:
  - {name: y1_both, unit: cm, range: [0, 67], tolerance: 0.2}
