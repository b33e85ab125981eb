# expect: 12:11 solver.method: unknown method `gradient-descent`, expected one of gdmi, gdmi-amortized, gdmi-paper, direct, indirect, dls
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
  method: gradient-descent
  max_calls: 100
