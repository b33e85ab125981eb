# expect: 5:25 200 is outside the range [0, 150] of input `Q1`
plant:
  kind: three-tank
  schedule:
    Q1: [[0, 20], [800, 200]]
actions:
  - {name: leak1, range: [0, 0.5]}
goal:
  - {name: y1_both, unit: cm, range: [0, 67], tolerance: 0.2}
