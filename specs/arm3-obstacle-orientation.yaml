# Four goals at once (the seed's 4.4): a target position, a target end-link orientation
# and a one-sided bound on the arm's clearance from an obstacle, with a linear constraint
# on the joints besides. Three joints for three targets and a bound: each goal has at
# most a few solutions, and the clearance rules some of them out.
name: arm3-obstacle-orientation
description: Three-link planar arm placing its end effector at a point and an angle while its links keep 0.05 m from a disc.

plant:
  kind: arm
  links: [1.0, 0.8, 0.6]
  base: [0.0, 0.0]
  obstacles:                # clearance: least distance from any link to the disc's edge
    - {center: [1.2, 0.6], radius: 0.3}

actions:
  - {name: q1, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q2, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q3, unit: rad, range: [-pi, pi], encoding: sincos}

constraints:                # the last two joints together bend at most 2.5 rad either way
  - {coefficients: [0.0, 1.0, 1.0], min: -2.5, max: 2.5}

goal:
  - {name: x, unit: m, range: [-2.4, 2.4], tolerance: 0.024}
  - {name: y, unit: m, range: [-2.4, 2.4], tolerance: 0.024}
  # the last link's absolute angle, q1 + q2 + q3 wrapped: compared the short way round
  - {name: orientation, unit: rad, range: [-pi, pi], encoding: sincos, tolerance: 0.03}
  - {name: clearance, unit: m, range: [-0.6, 2.4], min: 0.05}   # one-sided: at least 0.05 m

learner:
  hidden: [30]

solver:
  method: gdmi
  max_calls: 2000
  seed: 1

goals:
  - {x: 1.595, y: 1.561, orientation: 0.3}
  - {x: 1.956, y: -0.240, orientation: 0.7, clearance: 0.1}

evaluation:                 # outcomes of random feasible actions that keep the clearance
  goals: 500
