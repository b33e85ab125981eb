# expect: 2:8 plant: invalid type: integer `3`, expected a mapping of the plant's fields
plant: 3
actions:
  - {name: u1, range: [-1, 1]}
goal:
  - {name: y1, range: [-2, 2], tolerance: 0.01}
