# expect: 5:12 the three-tank plant has no fault `leak4`; expected one of leak1, leak2
plant: {kind: three-tank}
actions:
  - {name: leak1, range: [0, 0.5]}
  - {name: leak4, range: [0, 0.5]}
goal:
  - {name: y1_both, unit: cm, range: [0, 67], tolerance: 0.2}
