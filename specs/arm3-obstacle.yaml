# Reach a point while keeping clear of an obstacle: two goals at once (the seed's 4.4),
# a target position and a one-sided bound on the arm's clearance, with a linear
# constraint on the joints besides.
name: arm3-obstacle
description: Three-link planar arm reaching points while its links keep 0.05 m from a disc.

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
  - {name: clearance, unit: m, range: [-0.6, 2.4], min: 0.05}   # one-sided: at least 0.05 m

learner:
  hidden: [30]

solver:
  method: gdmi
  max_calls: 2000
  seed: 1

goals:                      # beside the disc, and behind it (the links must go round)
  - {x: 1.2, y: 1.1}
  - {x: 1.7, y: 0.4, clearance: 0.1}

evaluation:                 # outcomes of random feasible actions that keep the clearance
  goals: 500
