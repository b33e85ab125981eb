# expect: 9:12 the symptom `w_high` reads the signal at 0.95 s, after the run ends (0.6 s)
plant:
  kind: dc-motor
  stop_time: 0.6
actions:
  - {name: resistance, range: [0, 1]}
goal:
  - {name: w_start, unit: rad/s, range: [0, 200], tolerance: 0.5}
  - {name: w_high, unit: rad/s, range: [0, 300], tolerance: 0.5}
