# expect: 13:22 `z` is not a goal component
plant:
  kind: arm
  links: [1.0, 0.5]
actions:
  - {name: q1, unit: rad, range: [-pi, pi]}
  - {name: q2, unit: rad, range: [-pi, pi]}
goal:
  - {name: x, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
  - {name: y, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
goals:
  - {x: 1.0, y: 0.5}
  - {x: 1.0, y: 0.5, z: 0.2}
