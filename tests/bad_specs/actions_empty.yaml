# expect: 5:10 actions: expected at least one action component
plant:
  kind: arm
  links: [1.0, 0.5]
actions: []
goal:
  - {name: x, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
  - {name: y, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
