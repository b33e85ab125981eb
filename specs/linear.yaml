# A linear plant y = M x + b: three actions, two outcomes. Its inverse is known (every
# goal within reach has a line of solutions), so it checks methods and specs cheaply.
name: linear
description: Linear plant y = M x + b, three actions for a two-component goal.

plant:
  kind: linear
  # One row per goal component (y1, y2), one coefficient per action (u1, u2, u3).
  matrix:
    - [1.0, 0.5, -0.3]
    - [0.2, -1.0, 0.8]
  offset: [0.1, -0.2]

actions:
  - {name: u1, range: [-1, 1]}
  - {name: u2, range: [-1, 1]}
  - {name: u3, range: [-1, 1]}

goal:
  - {name: y1, range: [-2, 2], tolerance: 0.01}
  - {name: y2, range: [-2.5, 2.5], tolerance: 0.01}

learner:
  hidden: [16]

solver:
  max_calls: 500
  seed: 1

goals:
  - {y1: 0.5, y2: -0.3}
  - {y1: -1.0, y2: 1.0}
  - {y1: 0.92, y2: -0.6}

evaluation:
  goals: 50
