# The default scenario of scripts/run: two minutes, a gust from 9 to 13 m/s and back.
name: dtu10mw_quick
description: DTU 10 MW baseline controller, 120 s, wind step 9 -> 13 -> 10 m/s
turbine: ../turbines/dtu10mw.yaml
controller: ../controllers/dtu10mw.yaml
duration_s: 120
control_step_s: 0.05
seed: 1
wind:
  type: steps
  initial: 9.0
  times_s: [30, 80]
  values: [13.0, 10.0]
