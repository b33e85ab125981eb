# expect: 4:10 plant.links: expected at least one link length
plant:
  kind: arm
  links: []
actions:
  - {name: q1, unit: rad, range: [-pi, pi]}
goal:
  - {name: x, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
  - {name: y, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
