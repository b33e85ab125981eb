# Fault diagnosis of Isermann's 550 W DC motor run as the project's FMI 3.0 FMU: the faults
# are the actions (magnitudes in [0, 1]), the symptoms the goal. One plant call runs the
# scripted experiment from rest (1 s): 24 V start-up, reversal to -24 V, 24 V under a 1 N.m
# test load from 0.5 s, 60 V under the same load from 0.75 s.
# Symptoms: <s>_rest the sensor at rest (t = 0); <s>_<phase> the mean over a phase's last
# 50 ms; <s>_<phase>_rise the mean over its first 50 ms (s: I current, w speed).
# The same faults and symptoms as specs/dc_motor_diagnosis.yaml, declared in the FMU's terms.
# The FMU's load profile (resources/) is 0 before 0.5 s and 1 after: the test load is
# scheduled from 0.5 s on, so both apply the same load.
# Build the FMU first:  cargo run --release -p gdmi-fmu-pack (writes target/fmus/dc_motor.fmu)
name: dc-motor-diagnosis-fmu
description: Winding, bearing, flux, sensor and load faults of the DC motor from current and speed symptoms (dc_motor.fmu, FMI 3.0).

plant:
  kind: fmu
  path: ../target/fmus/dc_motor.fmu
  stop_time: 1
  step: 0.001               # communication step [s]; the FMU integrates in 0.1 ms steps
  timeout: 10
  schedule:                 # the experiment: voltage [V], test load [N.m] from each time [s] on
    U: [[0, 24], [0.25, -24], [0.5, 24], [0.75, 60]]
    M_L: [[0, 0], [0.5, 1]]
  bind:                     # actions to the FMU's fault parameters
    resistance: f_R
    coulomb: f_F0
    viscous: f_F1
    flux_loss: f_Psi
    current_offset: f_I_offset
    current_gain: f_I_gain
    speed_offset: f_w_offset
    speed_gain: f_w_gain
    load: f_M_L
  outcomes:                 # the built-in plant's symptoms, as features of the FMU's outputs
    I_rest: {variable: I, feature: at, time: 0}
    w_rest: {variable: w, feature: at, time: 0}
    I_start: {variable: I, feature: mean, window: [0.2, 0.25]}
    w_start: {variable: w, feature: mean, window: [0.2, 0.25]}
    I_start_rise: {variable: I, feature: mean, window: [0, 0.05]}
    w_start_rise: {variable: w, feature: mean, window: [0, 0.05]}
    I_rev: {variable: I, feature: mean, window: [0.45, 0.5]}
    w_rev: {variable: w, feature: mean, window: [0.45, 0.5]}
    I_rev_rise: {variable: I, feature: mean, window: [0.25, 0.3]}
    w_rev_rise: {variable: w, feature: mean, window: [0.25, 0.3]}
    I_load: {variable: I, feature: mean, window: [0.7, 0.75]}
    w_load: {variable: w, feature: mean, window: [0.7, 0.75]}
    I_load_rise: {variable: I, feature: mean, window: [0.5, 0.55]}
    w_load_rise: {variable: w, feature: mean, window: [0.5, 0.55]}
    I_high: {variable: I, feature: mean, window: [0.95, 1]}
    w_high: {variable: w, feature: mean, window: [0.95, 1]}
    I_high_rise: {variable: I, feature: mean, window: [0.75, 0.8]}
    w_high_rise: {variable: w, feature: mean, window: [0.75, 0.8]}

actions:
  - {name: resistance, range: [0, 1]}   # winding resistance rise (fraction of +100 %)
  - {name: coulomb, range: [0, 1]}   # Coulomb friction rise (fraction of +200 %)
  - {name: viscous, range: [0, 1]}   # viscous friction rise (fraction of +200 %)
  - {name: flux_loss, range: [0, 1]}   # flux loss (fraction of -50 %)
  - {name: current_offset, range: [0, 1]}   # current sensor offset (fraction of 0.5 A)
  - {name: current_gain, range: [0, 1]}   # current sensor gain error (fraction of 10 %)
  - {name: speed_offset, range: [0, 1]}   # speed sensor offset (fraction of 5 rad/s)
  - {name: speed_gain, range: [0, 1]}   # speed sensor gain error (fraction of 10 %)
  - {name: load, range: [0, 1]}   # extra load torque (fraction of 0.5 N.m)

goal:                       # current [A] and speed [rad/s] symptoms
  - {name: I_rest, unit: A, range: [-0.5, 1], tolerance: 0.02}
  - {name: w_rest, unit: rad/s, range: [-5, 10], tolerance: 0.5}
  - {name: I_start, unit: A, range: [0, 8], tolerance: 0.02}
  - {name: w_start, unit: rad/s, range: [0, 200], tolerance: 0.5}
  - {name: I_start_rise, unit: A, range: [0, 20], tolerance: 0.02}
  - {name: w_start_rise, unit: rad/s, range: [0, 100], tolerance: 0.5}
  - {name: I_rev, unit: A, range: [-8, 4], tolerance: 0.02}
  - {name: w_rev, unit: rad/s, range: [-200, 0], tolerance: 0.5}
  - {name: I_rev_rise, unit: A, range: [-30, 0], tolerance: 0.02}
  - {name: w_rev_rise, unit: rad/s, range: [-50, 150], tolerance: 0.5}
  - {name: I_load, unit: A, range: [0, 16], tolerance: 0.02}
  - {name: w_load, unit: rad/s, range: [-50, 150], tolerance: 0.5}
  - {name: I_load_rise, unit: A, range: [0, 30], tolerance: 0.02}
  - {name: w_load_rise, unit: rad/s, range: [-150, 50], tolerance: 0.5}
  - {name: I_high, unit: A, range: [0, 16], tolerance: 0.02}
  - {name: w_high, unit: rad/s, range: [0, 300], tolerance: 0.5}
  - {name: I_high_rise, unit: A, range: [0, 40], tolerance: 0.02}
  - {name: w_high_rise, unit: rad/s, range: [0, 200], tolerance: 0.5}

learner:
  hidden: [40]

solver:
  max_calls: 300
  seed: 1

evaluation:
  goals: 20

# Diagnosis, as in dc_motor_diagnosis.yaml (the same sensors; see there).
diagnosis:
  scenarios: 9000
  sensors:
    I: {noise: 0.05}
    w: {noise: 0.5}
