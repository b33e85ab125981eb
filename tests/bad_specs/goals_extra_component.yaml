# expect: 13:25 goals[1].z: `z` is not a goal component; expected x, y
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
