# expect: 4:15 `h1_0` must be a level within [0, 62] cm, found 70
plant:
  kind: three-tank
  set: {h1_0: 70}
actions:
  - {name: leak1, range: [0, 0.5]}
goal:
  - {name: y1_both, unit: cm, range: [0, 67], tolerance: 0.2}
