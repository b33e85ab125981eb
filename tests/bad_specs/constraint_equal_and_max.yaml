# expect: 11:54 constraints[0].equal: `equal:` stands alone
plant: {kind: arm, links: [1.0, 0.8, 0.6]}
actions:
  - {name: q1, unit: rad, range: [-pi, pi]}
  - {name: q2, unit: rad, range: [-pi, pi]}
  - {name: q3, unit: rad, range: [-pi, pi]}
goal:
  - {name: x, unit: m, range: [-2.4, 2.4], tolerance: 0.01}
  - {name: y, unit: m, range: [-2.4, 2.4], tolerance: 0.01}
constraints:
  - {coefficients: [1.0, 1.0, 0.0], max: 1.0, equal: 0.5}
