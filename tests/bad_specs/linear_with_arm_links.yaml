# expect: 5:3 plant.links: unknown field `links`, expected one of `kind`, `matrix`, `offset` (`links` is a field of `kind: arm`, not of `kind: linear`)
plant:
  kind: linear
  matrix: [[1.0, 0.5], [0.2, -1.0]]
  links: [1.0, 0.5]
actions:
  - {name: u1, range: [-1, 1]}
  - {name: u2, range: [-1, 1]}
goal:
  - {name: y1, range: [-2, 2], tolerance: 0.01}
  - {name: y2, range: [-2, 2], tolerance: 0.01}
