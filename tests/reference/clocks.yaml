# The FMI project's Reference FMU Clocks offers scheduled execution only (its clocks are
# activated by the importer): gdmi refuses it, and the check says why.
name: reference-clocks
description: A spec gdmi refuses (Reference FMU Clocks, FMI 3.0, scheduled execution only).

plant:
  kind: fmu
  path: ../../../shared/fmus/reference/fmi3/Clocks.fmu

actions:
  - {name: input2, range: [0, 5], encoding: integer}

goal:
  - {name: output3, range: [0, 10], tolerance: 0.5}
