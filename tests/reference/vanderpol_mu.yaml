# The damping mu of the FMI project's Reference FMU VanDerPol (FMI 2.0) from its trace:
# the position x0 at t = 1 s and t = 2 s (both rise with mu on [0.5, 3]).
name: reference-vanderpol-mu
description: mu of the van der Pol oscillator from x0 at 1 s and 2 s (Reference FMU, FMI 2.0).

plant:
  kind: fmu
  path: ../../../shared/fmus/reference/fmi2/VanDerPol.fmu
  stop_time: 2.5
  step: 0.1
  timeout: 10
  outcomes:
    x0_1: {variable: x0, feature: at, time: 1}
    x0_2: {variable: x0, feature: at, time: 2}

actions:
  - {name: mu, range: [0.5, 3]}

goal:
  - {name: x0_1, range: [1.3, 1.9], tolerance: 0.002}
  - {name: x0_2, range: [-0.5, 1.6], tolerance: 0.002}

solver:
  max_calls: 60
  seed: 1
