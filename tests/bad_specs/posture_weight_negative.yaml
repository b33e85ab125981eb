# expect: 7:79 actions[1].posture_weight: expected a number of at least 0, found -1
plant:
  kind: arm
  links: [1.0, 0.5]
actions:
  - {name: q1, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q2, unit: rad, range: [-pi, pi], encoding: sincos, posture_weight: -1}
goal:
  - {name: x, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
  - {name: y, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
solver:
  method: gdmi
  settings: {posture: 0.1}
