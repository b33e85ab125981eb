# expect: 8:12 the three-tank plant has no symptom `y4_both`; expected one of y1_empty
plant:
  kind: three-tank
actions:
  - {name: leak1, range: [0, 0.5]}
goal:
  - {name: y1_both, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y4_both, unit: cm, range: [0, 67], tolerance: 0.2}
