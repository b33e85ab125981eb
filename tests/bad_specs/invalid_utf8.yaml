# expect: 2:10 the file is not UTF-8 text
name: café
plant: {kind: arm, links: [1.0, 0.5]}
actions:
  - {name: q1, unit: rad, range: [-pi, pi]}
  - {name: q2, unit: rad, range: [-pi, pi]}
goal:
  - {name: x, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
  - {name: y, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
