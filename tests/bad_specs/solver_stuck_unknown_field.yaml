# expect: 12:12 unknown field `typo`, expected `absolute` or `relative`
plant: {kind: arm, links: [1.0, 0.5]}
actions:
  - {name: q1, range: [-pi, pi]}
  - {name: q2, range: [-pi, pi]}
goal:
  - {name: x, range: [-1.5, 1.5], tolerance: 0.01}
  - {name: y, range: [-1.5, 1.5], tolerance: 0.01}
solver:
  method: gdmi-paper
  settings:
    stuck: {absolute: 0.01, relative: 0.3, typo: 1}
