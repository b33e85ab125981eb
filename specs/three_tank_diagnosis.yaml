# Fault diagnosis of the DTS200 three-tank machine (the built-in simulator): the
# faults are the actions (magnitudes in [0, 1]), the symptoms the goal. One plant call runs
# the scripted experiment from empty tanks (3200 s): pump 1 alone at 35 cm3/s, pump 2 alone at
# 35 cm3/s, both at 25 cm3/s (the benchmark's operating point), both at 10 cm3/s, 800 s each.
# Symptoms: <y>_empty the empty-tank reading (0-10 s); <y>_<phase> the mean over a phase's
# last 100 s; <y>_<phase>_rise the mean over its first 200 s.
# specs/three_tank_diagnosis_fmu.yaml declares the same diagnosis on the project's FMU.
# Ambiguity: a tank-2 leak and a clogged outflow pipe act on tank 2's outflow alone and in
# opposite directions, so together only leak2 - 0.6 clog20 shows (see plants/three-tank).
name: three-tank-diagnosis
description: Leaks, clogging, pump loss and sensor bias of the three-tank machine from the level sensors' symptoms (built-in simulator).

plant:
  kind: three-tank
  # The built-in experiment, written out (leave these out for the same defaults).
  stop_time: 3200
  step: 10                  # communication step [s]
  schedule:                 # pump flows [cm3/s] from each time [s] on
    Q1: [[0, 35], [800, 0], [1600, 25], [2400, 10]]
    Q2: [[0, 0], [800, 35], [1600, 25], [2400, 10]]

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

# Diagnosis (gdmi train / diagnose / evaluate --scenarios). Noise: the level sensors'
# 0.3 cm white noise on each 10 s sample (0.5 % of the 62 cm tank); each symptom's follows
# from its window (the trapezoid mean over the samples it reads): 0.21 cm for the two
# empty-tank samples, 0.092 cm for a phase's last 100 s, 0.066 cm for its first 200 s.
diagnosis:
  scenarios: 9000           # training simulations (the budget is 10 000 plant calls)
  sensors:                  # noise per sample of each recorded signal [cm]
    y1: {noise: 0.3}
    y2: {noise: 0.3}
    y3: {noise: 0.3}
