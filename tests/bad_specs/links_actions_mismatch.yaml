# expect: 6:3 actions: the arm has 3 links, so it takes 3 joint angles; found 2 action components
plant:
  kind: arm
  links: [1.0, 0.8, 0.6]
actions:
  - {name: q1, unit: rad, range: [-pi, pi]}
  - {name: q2, unit: rad, range: [-pi, pi]}
goal:
  - {name: x, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
  - {name: y, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
