# expect: 5:19 plant.freeze.joint: no action component is called `elbow`; expected one of q1, q2
plant:
  kind: arm
  links: [1.0, 0.5]
  freeze: {joint: elbow, after_calls: 100}
actions:
  - {name: q1, unit: rad, range: [-pi, pi]}
  - {name: q2, unit: rad, range: [-pi, pi]}
goal:
  - {name: x, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
  - {name: y, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
