# Reach a point with a given end-link orientation: three goal components for three
# joints, so each goal has (generically) one or two solutions rather than a curve.
name: arm3-orientation
description: Three-link planar arm placing its end effector at a point and an angle.

plant:
  kind: arm
  links: [1.0, 0.8, 0.6]
  base: [0.0, 0.0]

actions:
  - {name: q1, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q2, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q3, unit: rad, range: [-pi, pi], encoding: sincos}

goal:
  - {name: x, unit: m, range: [-2.4, 2.4], tolerance: 0.024}
  - {name: y, unit: m, range: [-2.4, 2.4], tolerance: 0.024}
  # the last link's absolute angle, q1 + q2 + q3 wrapped: compared the short way round
  - {name: orientation, unit: rad, range: [-pi, pi], encoding: sincos, tolerance: 0.03}

learner:
  hidden: [30]

solver:
  method: gdmi
  max_calls: 2000
  seed: 1

goals:
  - {x: 1.2, y: 1.1, orientation: 0.0}
  - {x: -0.9, y: 1.4, orientation: pi/2}

evaluation:                 # outcomes of random actions: reachable with their orientation
  goals: 500
