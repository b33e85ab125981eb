# expect: 12:12 goal[2].name: an arm has no outcome `q7_x`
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
  - {name: q7_x, range: [-2, 2], tolerance: 0.1}
