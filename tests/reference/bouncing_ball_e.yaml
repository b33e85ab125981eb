# The coefficient of restitution e of the FMI project's Reference FMU BouncingBall
# (FMI 2.0) from the height the ball reaches after its first bounce (about e² m; the
# ball falls from 1 m and first bounces at 0.45 s).
name: reference-bouncing-ball-e
description: e of the bouncing ball from its height after the first bounce (Reference FMU, FMI 2.0).

plant:
  kind: fmu
  path: ../../../shared/fmus/reference/fmi2/BouncingBall.fmu
  stop_time: 1.5
  step: 0.01
  timeout: 10
  outcomes:
    rebound: {variable: h, feature: max, window: [0.5, 1.5]}

actions:
  - {name: e, range: [0.5, 1]}       # the range the FMU declares

goal:
  - {name: rebound, unit: m, range: [0, 1], tolerance: 0.002}

solver:
  max_calls: 40
  seed: 1
