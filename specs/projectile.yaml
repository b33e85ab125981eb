# A projectile with quadratic air drag (g = 9.81, drag -0.02 |v| v), launched from the
# ground: the launch angle and speed that land it at a given range with a given apex.
# The plant is a worker in plain Python (examples/plants/projectile), run by the plant
# protocol (docs/plant-protocol.md).
name: projectile
description: Projectile with quadratic drag; aim (angle, speed) at a range and an apex.

plant:
  kind: command
  command: [python3, ../examples/plants/projectile/projectile.py]
  timeout: 5
  startup_timeout: 30

actions:
  - {name: angle, unit: deg, range: [15, 75]}
  - {name: speed, unit: m/s, range: [10, 40]}

# What the actions reach (a 61 x 61 grid): range 4.40 m (75 deg, 10 m/s) to 55.69 m
# (37 deg, 40 m/s); apex 0.33 m (15 deg, 10 m/s) to 34.06 m (75 deg, 40 m/s).
goal:                       # tolerances: 0.5 % of each range
  - {name: range, unit: m, range: [4.3, 55.8], tolerance: 0.26}
  - {name: apex, unit: m, range: [0.3, 34.1], tolerance: 0.17}

learner:
  hidden: [16]

solver:
  max_calls: 300
  seed: 1

goals:                      # the outcomes of (30 deg, 25 m/s), (60, 35), (20, 15)
  - {range: 32.657, apex: 5.894}
  - {range: 39.698, apex: 24.246}
  - {range: 12.357, apex: 1.222}

evaluation:
  goals: 20                 # outcomes of random feasible actions: reachable
