# expect: 2:1 missing field `actions`
name: no-actions
plant:
  kind: arm
  links: [1.0, 0.5]
goal:
  - {name: x, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
  - {name: y, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
