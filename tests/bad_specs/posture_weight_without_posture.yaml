# expect: 6:63 actions[0].posture_weight: `posture_weight` weighs an action in `gdmi`'s pull toward home, which `solver: {method: gdmi}` does not make here: set `solver.settings.posture` above 0 (method gdmi or gdmi-amortized), or leave `posture_weight` out
plant:
  kind: arm
  links: [1.0, 0.5]
actions:
  - {name: q1, unit: rad, range: [-pi, pi], encoding: sincos, posture_weight: 0}
  - {name: q2, unit: rad, range: [-pi, pi], encoding: sincos}
goal:
  - {name: x, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
  - {name: y, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
solver:
  method: gdmi
