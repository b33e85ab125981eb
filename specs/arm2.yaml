# Two links: the inverse is known in closed form (elbow up or down), so results can be
# checked against it.
name: arm2
description: Two-link planar arm (links 1.0, 0.7); its inverse kinematics is closed-form.

plant:
  kind: arm
  links: [1.0, 0.7]

actions:
  - {name: q1, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q2, unit: rad, range: [-pi, pi], encoding: sincos}

goal:                       # tolerance: 1 % of the reach (1.7)
  - {name: x, unit: m, range: [-1.7, 1.7], tolerance: 0.017}
  - {name: y, unit: m, range: [-1.7, 1.7], tolerance: 0.017}

learner:
  hidden: [30]

solver:
  max_calls: 2000
  seed: 1

goals:
  - {x: 1.0, y: 0.8}
  - {x: -0.6, y: -0.9}

evaluation:
  goals: 200
  sample: {kind: disk, radius: [0.3, 1.7]}   # the annulus the arm can reach
