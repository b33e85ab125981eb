# expect: 13:48 goal[2].min: expected a bound within the component's range [-0.6, 2.4], found 3
plant:
  kind: arm
  links: [1.0, 0.8, 0.6]
  obstacles: [{center: [1.2, 0.6], radius: 0.3}]
actions:
  - {name: q1, unit: rad, range: [-pi, pi]}
  - {name: q2, unit: rad, range: [-pi, pi]}
  - {name: q3, unit: rad, range: [-pi, pi]}
goal:
  - {name: x, unit: m, range: [-2.4, 2.4], tolerance: 0.01}
  - {name: y, unit: m, range: [-2.4, 2.4], tolerance: 0.01}
  - {name: clearance, range: [-0.6, 2.4], min: 3}
