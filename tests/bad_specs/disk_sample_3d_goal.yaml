# expect: 14:18 evaluation.sample.kind: a disk needs a 2-D goal, but the goal has 3 components
plant:
  kind: arm
  links: [1.0, 0.5]
actions:
  - {name: q1, unit: rad, range: [-pi, pi]}
  - {name: q2, unit: rad, range: [-pi, pi]}
goal:
  - {name: x, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
  - {name: y, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
  - {name: orientation, unit: rad, range: [-pi, pi], tolerance: 0.05}
evaluation:
  goals: 100
  sample: {kind: disk}
