# expect: 14:17 a noise of standard deviation 0: expected one a number can hold
plant:
  kind: three-tank
  outcomes:
    y1_a: {variable: y1, feature: mean, window: [700, 800]}
    y1_b: {variable: y1, feature: mean, window: [1500, 1600]}
actions:
  - {name: leak1, range: [0, 0.5]}
goal:
  - {name: y1_a, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y1_b, unit: cm, range: [0, 67], tolerance: 0.2}
diagnosis:
  sensors:
    y1: {noise: 1e-200}
