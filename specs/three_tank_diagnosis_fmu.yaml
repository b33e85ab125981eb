# Fault diagnosis of the DTS200 three-tank machine run as the project's FMI 2.0 FMU: the
# faults are the actions (magnitudes in [0, 1]), the symptoms the goal. One plant call runs
# the scripted experiment from empty tanks (3200 s): pump 1 alone at 35 cm3/s, pump 2 alone at
# 35 cm3/s, both at 25 cm3/s (the benchmark's operating point), both at 10 cm3/s, 800 s each.
# Symptoms: <y>_empty the empty-tank reading (0-10 s); <y>_<phase> the mean over a phase's
# last 100 s; <y>_<phase>_rise the mean over its first 200 s.
# The same faults and symptoms as specs/three_tank_diagnosis.yaml, declared in the FMU's terms.
# Build the FMU first:  cargo run --release -p gdmi-fmu-pack (writes target/fmus/three_tank.fmu)
name: three-tank-diagnosis-fmu
description: Leaks, clogging, pump loss and sensor bias of the three-tank machine from the level sensors' symptoms (three_tank.fmu, FMI 2.0).

plant:
  kind: fmu
  path: ../target/fmus/three_tank.fmu
  stop_time: 3200
  step: 10                  # communication step [s]
  timeout: 10
  schedule:                 # the experiment: pump flows [cm3/s] from each time [s] on
    Q1: [[0, 35], [800, 0], [1600, 25], [2400, 10]]
    Q2: [[0, 0], [800, 35], [1600, 25], [2400, 10]]
  bind:                     # actions to the FMU's fault parameters (default: same name)
    pump_loss1: loss1
    pump_loss2: loss2
  outcomes:                 # the built-in plant's symptoms, as features of the FMU's outputs
    y1_empty: {variable: y1, feature: mean, window: [0, 10]}
    y2_empty: {variable: y2, feature: mean, window: [0, 10]}
    y3_empty: {variable: y3, feature: mean, window: [0, 10]}
    y1_q1: {variable: y1, feature: mean, window: [700, 800]}
    y2_q1: {variable: y2, feature: mean, window: [700, 800]}
    y3_q1: {variable: y3, feature: mean, window: [700, 800]}
    y1_q1_rise: {variable: y1, feature: mean, window: [0, 200]}
    y2_q1_rise: {variable: y2, feature: mean, window: [0, 200]}
    y3_q1_rise: {variable: y3, feature: mean, window: [0, 200]}
    y1_q2: {variable: y1, feature: mean, window: [1500, 1600]}
    y2_q2: {variable: y2, feature: mean, window: [1500, 1600]}
    y3_q2: {variable: y3, feature: mean, window: [1500, 1600]}
    y1_q2_rise: {variable: y1, feature: mean, window: [800, 1000]}
    y2_q2_rise: {variable: y2, feature: mean, window: [800, 1000]}
    y3_q2_rise: {variable: y3, feature: mean, window: [800, 1000]}
    y1_both: {variable: y1, feature: mean, window: [2300, 2400]}
    y2_both: {variable: y2, feature: mean, window: [2300, 2400]}
    y3_both: {variable: y3, feature: mean, window: [2300, 2400]}
    y1_both_rise: {variable: y1, feature: mean, window: [1600, 1800]}
    y2_both_rise: {variable: y2, feature: mean, window: [1600, 1800]}
    y3_both_rise: {variable: y3, feature: mean, window: [1600, 1800]}
    y1_low: {variable: y1, feature: mean, window: [3100, 3200]}
    y2_low: {variable: y2, feature: mean, window: [3100, 3200]}
    y3_low: {variable: y3, feature: mean, window: [3100, 3200]}
    y1_low_rise: {variable: y1, feature: mean, window: [2400, 2600]}
    y2_low_rise: {variable: y2, feature: mean, window: [2400, 2600]}
    y3_low_rise: {variable: y3, feature: mean, window: [2400, 2600]}

actions:
  - {name: leak1, range: [0, 0.5]}   # leak of tank 1 (fraction of the pipe section)
  - {name: leak2, range: [0, 0.5]}
  - {name: leak3, range: [0, 0.5]}
  - {name: clog13, range: [0, 0.4]}   # clogging of the pipe 1->3
  - {name: clog32, range: [0, 0.4]}
  - {name: clog20, range: [0, 0.4]}
  - {name: pump_loss1, range: [0, 0.5]}   # loss of pump 1's flow
  - {name: pump_loss2, range: [0, 0.5]}
  - {name: bias1, range: [0, 1]}   # bias of sensor 1 (fraction of 5 cm)
  - {name: bias2, range: [0, 1]}
  - {name: bias3, range: [0, 1]}

goal:                       # level-sensor symptoms [cm]
  - {name: y1_empty, unit: cm, range: [0, 10], tolerance: 0.2}
  - {name: y2_empty, unit: cm, range: [0, 10], tolerance: 0.2}
  - {name: y3_empty, unit: cm, range: [0, 10], tolerance: 0.2}
  - {name: y1_q1, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y2_q1, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y3_q1, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y1_q1_rise, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y2_q1_rise, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y3_q1_rise, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y1_q2, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y2_q2, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y3_q2, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y1_q2_rise, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y2_q2_rise, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y3_q2_rise, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y1_both, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y2_both, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y3_both, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y1_both_rise, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y2_both_rise, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y3_both_rise, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y1_low, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y2_low, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y3_low, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y1_low_rise, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y2_low_rise, unit: cm, range: [0, 67], tolerance: 0.2}
  - {name: y3_low_rise, unit: cm, range: [0, 67], tolerance: 0.2}

learner:
  hidden: [40]

solver:
  max_calls: 300
  seed: 1

evaluation:
  goals: 20

# Diagnosis, as in three_tank_diagnosis.yaml (the same sensors; see there).
diagnosis:
  scenarios: 9000
  sensors:
    y1: {noise: 0.3}
    y2: {noise: 0.3}
    y3: {noise: 0.3}
