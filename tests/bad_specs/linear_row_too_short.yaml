# expect: 6:7 plant.matrix[1]: expected 3 coefficients in the row of `y2`, one per action (u1, u2, u3), found 2
plant:
  kind: linear
  matrix:
    - [1.0, 0.5, -0.3]
    - [0.2, -1.0]
actions:
  - {name: u1, range: [-1, 1]}
  - {name: u2, range: [-1, 1]}
  - {name: u3, range: [-1, 1]}
goal:
  - {name: y1, range: [-2, 2], tolerance: 0.01}
  - {name: y2, range: [-2.5, 2.5], tolerance: 0.01}
