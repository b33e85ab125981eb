# arm3 with its joint angles coded linearly over [-pi, pi] instead of as (sin, cos):
# each end of the range is a wall, and a learner's output must jump from pi to -pi
# behind the base. Kept to measure what the coding of an action does to each method.
name: arm3-linear
description: Three-link planar arm (links 1.0, 0.8, 0.6) reaching points of its disk.

plant:
  kind: arm
  links: [1.0, 0.8, 0.6]
  base: [0.0, 0.0]

actions:
  - {name: q1, unit: rad, range: [-pi, pi]}
  - {name: q2, unit: rad, range: [-pi, pi]}
  - {name: q3, unit: rad, range: [-pi, pi]}

goal:                       # tolerance: 1 % of the reach (2.4)
  - {name: x, unit: m, range: [-2.4, 2.4], tolerance: 0.024}
  - {name: y, unit: m, range: [-2.4, 2.4], tolerance: 0.024}

learner:
  kind: mlp
  hidden: [30]
  activation: tanh
  output: linear

solver:
  method: gdmi-paper
  max_calls: 2000
  seed: 1
  settings:                 # the seed loop's (these are its defaults)
    learning_rate: 0.2
    stuck: {absolute: 0.001, relative: 0.3}
    perturbation: 0.5
    patience: 100
    jolt: 0.5

goals:                      # A, B, then A again (the seed's 4.2)
  - {x: 1.2, y: 1.1}
  - {x: -0.9, y: 1.4}
  - {x: 1.2, y: 1.1}

evaluation:
  goals: 500
  sample: {kind: disk, center: [0.0, 0.0], radius: [0.0, 2.4]}   # uniform by area
