# expect: 9:16 the plant reports no state
plant:
  kind: three-tank
actions:
  - {name: leak2, range: [0, 0.5]}
goal:
  - {name: y2_both, unit: cm, range: [0, 67], tolerance: 0.2}
learner:
  state_input: true
