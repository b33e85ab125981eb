# The armature voltage and load torque that give a target no-load speed and loaded
# current of Isermann's DC motor, run as the project's FMI 3.0 co-simulation FMU (its
# load profile, a step at 0.5 s, comes from the FMU's resources/ folder). Build first:
#   cargo run --release -p gdmi-fmu-pack        (writes target/fmus/dc_motor.fmu)
name: dc-motor-speed
description: Voltage U and load M_L for a target no-load speed and loaded current (dc_motor.fmu, FMI 3.0).

plant:
  kind: fmu
  path: ../target/fmus/dc_motor.fmu
  step: 0.01                # communication step [s]; the FMU integrates in 0.1 ms steps
  timeout: 10
  outcomes:
    w_idle: {variable: w, feature: mean, window: [0.3, 0.5]}   # before the load step
    I_load: {variable: I, feature: final}                      # after it

actions:
  - {name: U, unit: V, range: [10, 60]}
  - {name: M_L, unit: N.m, range: [0, 1.5]}

goal:
  - {name: w_idle, unit: rad/s, range: [0, 200], tolerance: 0.5}
  - {name: I_load, unit: A, range: [0, 5], tolerance: 0.02}

learner:
  hidden: [20]

solver:
  max_calls: 400
  seed: 1

goals:
  - {w_idle: 70.6, I_load: 2.0}    # 24 V no-load speed; a load of about 0.5 N·m
  - {w_idle: 150.0, I_load: 4.0}

evaluation:
  goals: 20
