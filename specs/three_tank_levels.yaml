# The pump flows that give target levels in tanks 1 and 2 of the DTS200 three-tank
# machine, run as the project's FMI 2.0 co-simulation FMU. Build the FMU first:
#   cargo run --release -p gdmi-fmu-pack        (writes target/fmus/three_tank.fmu)
name: three-tank-levels
description: Pump flows Q1, Q2 for target levels of tanks 1 and 2 after 3000 s (three_tank.fmu, FMI 2.0).

plant:
  kind: fmu
  path: ../target/fmus/three_tank.fmu
  stop_time: 3000           # the slowest time constant is ~416 s: levels have settled
  step: 20                  # communication step [s]
  timeout: 10               # wall-clock limit of one rollout [s]
  set: {leak3: 0.0}         # values set before initialisation on every rollout
  outcomes:                 # what each goal component reads off the traces
    h1: {variable: y1, feature: final}
    h2: {variable: y2, feature: mean, window: [2800, 3000]}

actions:                    # bound to the FMU inputs of the same name
  - {name: Q1, unit: cm3/s, range: [5, 35]}
  - {name: Q2, unit: cm3/s, range: [5, 35]}

goal:
  - {name: h1, unit: cm, range: [0, 55], tolerance: 0.25}
  - {name: h2, unit: cm, range: [0, 30], tolerance: 0.25}

learner:
  hidden: [20]

solver:
  max_calls: 400
  seed: 1

goals:
  - {h1: 26.5, h2: 14.2}    # the benchmark's operating point (Q1 = Q2 = 25 cm3/s)
  - {h1: 40.0, h2: 20.0}

evaluation:
  goals: 20
