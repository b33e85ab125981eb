# A redundant arm: ten joints for a two-dimensional goal, the same total reach (2.4)
# as arm3. Infinitely many configurations reach each point.
name: arm10
description: Ten-link planar arm (ten links of 0.24), highly redundant.

plant:
  kind: arm
  links: [0.24, 0.24, 0.24, 0.24, 0.24, 0.24, 0.24, 0.24, 0.24, 0.24]

actions:
  - {name: q1, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q2, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q3, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q4, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q5, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q6, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q7, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q8, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q9, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q10, unit: rad, range: [-pi, pi], encoding: sincos}

goal:
  - {name: x, unit: m, range: [-2.4, 2.4], tolerance: 0.024}
  - {name: y, unit: m, range: [-2.4, 2.4], tolerance: 0.024}

learner:
  hidden: [30]

solver:
  max_calls: 2000
  seed: 1

goals:
  - {x: 1.5, y: 0.5}

evaluation:
  goals: 200
  sample: {kind: disk, radius: [0.0, 2.4]}
