# A highly redundant arm: 50 joints for a two-dimensional goal, the same total reach
# (2.4) as arm3 and arm10 (issue 19). From random curled postures local searches
# collapse here; docs/comparison.md has the figures.
name: arm50
description: 50-link planar arm (50 links of 0.048), highly redundant.

plant:
  kind: arm
  links: [0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048, 0.048]

actions:
  - {name: q1, unit: rad, range: [-pi, pi], encoding: sincos, posture_weight: 0}   # the base: free of the pull toward home
  - {name: q2, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q3, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q4, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q5, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q6, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q7, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q8, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q9, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q10, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q11, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q12, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q13, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q14, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q15, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q16, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q17, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q18, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q19, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q20, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q21, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q22, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q23, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q24, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q25, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q26, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q27, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q28, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q29, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q30, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q31, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q32, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q33, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q34, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q35, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q36, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q37, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q38, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q39, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q40, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q41, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q42, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q43, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q44, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q45, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q46, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q47, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q48, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q49, unit: rad, range: [-pi, pi], encoding: sincos}
  - {name: q50, unit: rad, range: [-pi, pi], encoding: sincos}

goal:
  - {name: x, unit: m, range: [-2.4, 2.4], tolerance: 0.024}
  - {name: y, unit: m, range: [-2.4, 2.4], tolerance: 0.024}

learner:
  hidden: [30]

solver:
  method: gdmi
  # A fresh net's first proposal is a random curled posture, from which local searches
  # collapse at this many joints: start near the straight arm instead; and measure the
  # secant model along 3 directions per step rather than in all 50 components, with
  # shorter steps; 2 replay steps per call (as good as 4 here, at 60 % of the cost);
  # and pull each step 20 % of the way back toward home within the model's null space,
  # the base joint q1 left free of that pull (`posture_weight: 0`); and try the
  # learner's correction steps even from a fresh net, whose inverse Jacobian, corrected
  # by Broyden's rule at every step, is a secant model with no first measurements
  # (docs/method.md, "Many joints").
  settings: {home: 0.05, directions: 3, max_trust: 0.5, replay_steps: 2, posture: 0.2, learned_steps: true}
  # For gdmi-amortized on this arm (training goals from home, docs/comparison.md):
  #   gdmi compare specs/arm50.yaml --methods 'gdmi-amortized[directions=3;restart_noise=0.02;learned_cut=1;max_trust=0.5;patience=200;train.home=0.05;posture=0.2]'
  max_calls: 2000
  seed: 1

goals:
  - {x: 1.5, y: 0.5}

evaluation:
  goals: 200
  sample: {kind: disk, radius: [0.0, 2.4]}
