# expect: 13:3 solver.learning_rate: the method's settings go under `solver.settings` and are checked against `solver.method`: write `solver: {method: gdmi-paper, settings: {learning_rate: ...}}` for the seed's loop
plant:
  kind: arm
  links: [1.0, 0.5]
actions:
  - {name: q1, unit: rad, range: [-pi, pi]}
  - {name: q2, unit: rad, range: [-pi, pi]}
goal:
  - {name: x, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
  - {name: y, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
solver:
  method: gdmi
  learning_rate: 0.2
