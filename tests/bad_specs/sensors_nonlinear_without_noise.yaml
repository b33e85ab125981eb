# expect: 11:5 `y1_peak` is the maximum of `y1`, which is not linear in its samples
plant:
  kind: three-tank
  outcomes:
    y1_a: {variable: y1, feature: mean, window: [700, 800]}
    y1_peak: {variable: y1, feature: max}
actions:
  - {name: leak1, range: [0, 0.5]}
goal:
  - {name: y1_a, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y1_peak, unit: cm, range: [0, 67], tolerance: 0.2}
diagnosis:
  sensors:
    y1: {noise: 0.3}
