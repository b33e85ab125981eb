# expect: 13:54 goal[2].max: a goal component is `min:` or `max:`, not both
plant:
  kind: arm
  links: [1.0, 0.8, 0.6]
  obstacles: [{center: [1, 1], radius: 0.2}]
actions:
  - {name: q1, unit: rad, range: [-pi, pi]}
  - {name: q2, unit: rad, range: [-pi, pi]}
  - {name: q3, unit: rad, range: [-pi, pi]}
goal:
  - {name: x, unit: m, range: [-2.4, 2.4], tolerance: 0.01}
  - {name: y, unit: m, range: [-2.4, 2.4], tolerance: 0.01}
  - {name: clearance, range: [-1, 2], min: 0.1, max: 0.5}
