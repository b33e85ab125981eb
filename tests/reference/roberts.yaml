# The FMI project's Reference FMU Roberts' default experiment runs to 1e8 s at a fixed
# internal step of 1e-3 s: it would not end, and the check says so (give a stop_time).
name: reference-roberts
description: A spec gdmi refuses (Reference FMU Roberts, FMI 3.0, default experiment to 1e8 s).

plant:
  kind: fmu
  path: ../../../shared/fmus/reference/fmi3/Roberts.fmu

actions:
  - {name: dae, range: [0, 1], encoding: boolean}

goal:
  - {name: y1, range: [0, 1], tolerance: 0.01}
