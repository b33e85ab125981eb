# expect: 6:5 the three-tank plant has no input `Q3`; expected one of Q1, Q2
plant:
  kind: three-tank
  schedule:
    Q1: [[0, 20]]
    Q3: [[0, 20]]
actions:
  - {name: leak1, range: [0, 0.5]}
goal:
  - {name: y1_both, unit: cm, range: [0, 67], tolerance: 0.2}
