# expect: 11:42 expected a probability below 0.5, found 0.7
plant:
  kind: arm
  links: [1.0, 0.5]
actions:
  - {name: q1, unit: rad, range: [-pi, pi]}
  - {name: q2, unit: rad, range: [-pi, pi]}
goal:
  - {name: x, unit: m, range: [-1.5, 1.5], tolerance: 0.01, noise: 0.01}
  - {name: y, unit: m, range: [-1.5, 1.5], tolerance: 0.01, noise: 0.01}
diagnosis: {scenarios: 100, false_alarm: 0.7}
