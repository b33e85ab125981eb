# expect: 14:17 solver.settings.damping_up: setting `damping_up`: expected a factor greater than 1, found 0.5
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
  method: dls
  settings:
    damping_up: 0.5
