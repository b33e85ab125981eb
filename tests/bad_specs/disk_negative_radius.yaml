# expect: 13:53 evaluation.sample.radius[0]: expected a radius of at least 0
plant:
  kind: arm
  links: [1.0, 0.5]
actions:
  - {name: q1, unit: rad, range: [-pi, pi]}
  - {name: q2, unit: rad, range: [-pi, pi]}
goal:
  - {name: x, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
  - {name: y, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
evaluation:
  goals: 100
  sample: {kind: disk, center: [0.0, 0.0], radius: [-0.5, 1.5]}
