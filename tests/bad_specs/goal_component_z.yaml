# expect: 10:12 goal[1].name: an arm has no outcome `z`; expected one of x, y, orientation
plant:
  kind: arm
  links: [1.0, 0.5]
actions:
  - {name: q1, unit: rad, range: [-pi, pi]}
  - {name: q2, unit: rad, range: [-pi, pi]}
goal:
  - {name: x, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
  - {name: z, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
