# expect: 12:12 goal[2].name: `clearance` measures the distance to obstacles, but the plant declares none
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
  - {name: clearance, range: [-1, 2], min: 0.1}
  - {name: elbow_x, range: [-2, 2], tolerance: 0.01}
