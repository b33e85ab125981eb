# expect: 5:40 plant.obstacles[0].radius: expected a number greater than 0
plant:
  kind: arm
  links: [1.0, 0.8, 0.6]
  obstacles: [{center: [1, 1], radius: 0}]
actions:
  - {name: q1, unit: rad, range: [-pi, pi]}
  - {name: q2, unit: rad, range: [-pi, pi]}
  - {name: q3, unit: rad, range: [-pi, pi]}
goal:
  - {name: x, unit: m, range: [-2.4, 2.4], tolerance: 0.01}
  - {name: y, unit: m, range: [-2.4, 2.4], tolerance: 0.01}
