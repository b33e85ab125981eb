# expect: 12:3 sensors are read off a recorded run
plant:
  kind: arm
  links: [1.0, 0.5]
actions:
  - {name: q1, unit: rad, range: [-pi, pi]}
  - {name: q2, unit: rad, range: [-pi, pi]}
goal:
  - {name: x, unit: m, range: [-1.5, 1.5], tolerance: 0.01, noise: 0.01}
  - {name: y, unit: m, range: [-1.5, 1.5], tolerance: 0.01, noise: 0.01}
diagnosis:
  sensors:
    x: {noise: 0.01}
