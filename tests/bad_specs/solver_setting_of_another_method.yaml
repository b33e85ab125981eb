# expect: 14:5 solver.settings.jolt: method `gdmi` has no setting `jolt`; its settings are learning_rate, replay_steps, learned_steps, trust, probe, directions, damping, patience, restart_noise, home, posture, progress, learned_cut, max_trust, min_trust, memory
plant:
  kind: arm
  links: [1.0, 0.5]
actions:
  - {name: q1, unit: rad, range: [-pi, pi]}
  - {name: q2, unit: rad, range: [-pi, pi]}
goal:
  - {name: x, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
  - {name: y, unit: m, range: [-1.5, 1.5], tolerance: 0.01}
solver:
  method: gdmi
  settings:
    jolt: 0.5
