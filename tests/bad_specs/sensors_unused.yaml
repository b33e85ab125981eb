# expect: 15:5 the sensor of `y2` gives no symptom its noise
plant:
  kind: three-tank
  outcomes:
    y1_a: {variable: y1, feature: mean, window: [700, 800]}
    y2_peak: {variable: y2, feature: max}
actions:
  - {name: leak1, range: [0, 0.5]}
goal:
  - {name: y1_a, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y2_peak, unit: cm, range: [0, 67], tolerance: 0.2, noise: 0.3}
diagnosis:
  sensors:
    y1: {noise: 0.3}
    y2: {noise: 0.3}
