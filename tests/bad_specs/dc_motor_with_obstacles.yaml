# expect: 3:9 `obstacles` is a field of `kind: arm`, not of `kind: dc-motor`
plant: {kind: dc-motor,
        obstacles: [{center: [0, 0], radius: 1}]}
actions:
  - {name: resistance, range: [0, 1]}
goal:
  - {name: speed_end, range: [0, 400], tolerance: 1}
