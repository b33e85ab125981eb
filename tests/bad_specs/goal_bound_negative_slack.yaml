# expect: 12:58 goal[2].tolerance: expected a number of at least 0
plant:
  kind: arm
  links: [1.0, 0.8, 0.6]
actions:
  - {name: q1, unit: rad, range: [-pi, pi]}
  - {name: q2, unit: rad, range: [-pi, pi]}
  - {name: q3, unit: rad, range: [-pi, pi]}
goal:
  - {name: x, unit: m, range: [-2.4, 2.4], tolerance: 0.01}
  - {name: y, unit: m, range: [-2.4, 2.4], tolerance: 0.01}
  - {name: elbow_y, range: [-2, 2], min: 0.1, tolerance: -0.1}
