# Fault diagnosis of Isermann's 550 W DC motor (the built-in simulator): the faults
# are the actions (magnitudes in [0, 1]), the symptoms the goal. One plant call runs the
# scripted experiment from rest (1 s): 24 V start-up, reversal to -24 V, 24 V under a 1 N.m
# test load from 0.5 s, 60 V under the same load from 0.75 s.
# Symptoms: <s>_rest the sensor at rest (t = 0); <s>_<phase> the mean over a phase's last
# 50 ms; <s>_<phase>_rise the mean over its first 50 ms (s: I current, w speed).
# specs/dc_motor_diagnosis_fmu.yaml declares the same diagnosis on the project's FMU.
name: dc-motor-diagnosis
description: Winding, bearing, flux, sensor and load faults of the DC motor from current and speed symptoms (built-in simulator).

plant:
  kind: dc-motor
  # The built-in experiment, written out (leave these out for the same defaults).
  stop_time: 1
  step: 0.001               # communication step [s]
  schedule:                 # voltage [V], test load [N.m] from each time [s] on
    U: [[0, 24], [0.25, -24], [0.5, 24], [0.75, 60]]
    M_L: [[0, 0], [0.5, 1]]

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

# Diagnosis (gdmi train / diagnose / evaluate --scenarios). Noise: the sensors' white
# noise on each 1 ms sample, 0.05 A and 0.5 rad/s; each symptom's follows from what it
# reads: the full 0.05 A and 0.5 rad/s for the readings at rest (one sample), 0.007 A and
# 0.07 rad/s for a mean over 50 ms (51 samples).
diagnosis:
  scenarios: 9000           # training simulations (the budget is 10 000 plant calls)
  sensors:                  # noise per sample of each recorded signal
    I: {noise: 0.05}        # A
    w: {noise: 0.5}         # rad/s
