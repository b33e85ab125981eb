# expect: 5:22 the three-tank plant has no signal `y4`; expected one of y1, y2, y3, h1, h2, h3
plant:
  kind: three-tank
  outcomes:
    late: {variable: y4, feature: mean, window: [3000, 3200]}
actions:
  - {name: leak1, range: [0, 0.5]}
goal:
  - {name: late, unit: cm, range: [0, 67], tolerance: 0.2}
