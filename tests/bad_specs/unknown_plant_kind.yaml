# expect: 3:9 plant.kind: unknown variant `robot`, expected one of `arm`, `fmu`, `three-tank`, `dc-motor`
plant:
  kind: robot
  links: [1.0, 0.5]
actions:
  - {name: q1, unit: rad, range: [-pi, pi]}
  - {name: q2, unit: rad, range: [-pi, pi]}
goal:
  - {name: x, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
  - {name: y, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
