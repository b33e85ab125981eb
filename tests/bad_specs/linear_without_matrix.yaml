# expect: 3:3 plant: a linear plant needs `matrix`
plant:
  kind: linear
  offset: [0.1, 0.2]
actions:
  - {name: u1, range: [-1, 1]}
goal:
  - {name: y1, range: [-2, 2], tolerance: 0.01}
  - {name: y2, range: [-2, 2], tolerance: 0.01}
