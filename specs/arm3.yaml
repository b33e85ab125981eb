# The seed's experiment (section 4): a three-link planar arm. The goal is the
# end-effector position, the action the three joint angles.
name: arm3
description: Three-link planar arm (links 1.0, 0.8, 0.6) reaching points of its disk.

plant:
  kind: arm
  links: [1.0, 0.8, 0.6]
  base: [0.0, 0.0]

actions:                    # revolute joints over the whole circle: coded (sin q, cos q),
                            # continuous where a linear code of the angle would jump at ±π
  - {name: q1, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q2, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q3, unit: rad, range: [-pi, pi], encoding: sincos}

goal:                       # tolerance: 1 % of the reach (2.4)
  - {name: x, unit: m, range: [-2.4, 2.4], tolerance: 0.024}
  - {name: y, unit: m, range: [-2.4, 2.4], tolerance: 0.024}

learner:
  kind: mlp
  hidden: [30]
  activation: tanh
  output: linear

solver:
  method: gdmi               # the default; `--method gdmi-paper` runs the seed's loop
  max_calls: 2000
  seed: 1

goals:                      # A, B, then A again (the seed's 4.2)
  - {x: 1.2, y: 1.1}
  - {x: -0.9, y: 1.4}
  - {x: 1.2, y: 1.1}

evaluation:
  goals: 500
  sample: {kind: disk, center: [0.0, 0.0], radius: [0.0, 2.4]}   # uniform by area
