# expect: 4:9 the dc-motor plant has no parameter `Rs`; expected one of R, L, Psi
plant:
  kind: dc-motor
  set: {Rs: 1.35}
actions:
  - {name: resistance, range: [0, 1]}
goal:
  - {name: I_load, unit: A, range: [0, 16], tolerance: 0.02}
