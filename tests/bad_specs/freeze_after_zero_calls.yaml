# expect: 5:36 plant.freeze.after_calls: expected a number of plant calls of at least 1
plant:
  kind: arm
  links: [1.0, 0.5]
  freeze: {joint: q2, after_calls: 0}
actions:
  - {name: q1, unit: rad, range: [-pi, pi]}
  - {name: q2, unit: rad, range: [-pi, pi]}
goal:
  - {name: x, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
  - {name: y, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
