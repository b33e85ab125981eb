# The rate k of the FMI project's Reference FMU Dahlquist (FMI 3.0, x' = -k x, explicit
# Euler at its fixed 0.1 s step) from x at t = 1 s.
name: reference-dahlquist-k
description: k of the Dahlquist test equation from x at 1 s (Reference FMU, FMI 3.0).

plant:
  kind: fmu
  path: ../../../shared/fmus/reference/fmi3/Dahlquist.fmu
  stop_time: 2
  step: 0.1
  timeout: 10
  outcomes:
    x_1: {variable: x, feature: at, time: 1}

actions:
  - {name: k, range: [0.5, 5]}

goal:
  - {name: x_1, range: [0, 1], tolerance: 0.001}

solver:
  max_calls: 40
  seed: 1
