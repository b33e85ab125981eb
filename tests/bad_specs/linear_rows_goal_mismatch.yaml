# expect: 4:11 plant.matrix: expected 2 rows, one per goal component (y1, y2), found 3
plant:
  kind: linear
  matrix: [[1.0, 0.5], [0.2, -1.0], [0.0, 1.0]]
actions:
  - {name: u1, range: [-1, 1]}
  - {name: u2, range: [-1, 1]}
goal:
  - {name: y1, range: [-2, 2], tolerance: 0.01}
  - {name: y2, range: [-2, 2], tolerance: 0.01}
