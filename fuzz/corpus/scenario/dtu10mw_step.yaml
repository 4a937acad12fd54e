# DTU 10 MW with its baseline controller, wind steps of 1 m/s every 60 s from 6 to 14 m/s:
# regions 1.5/2 through rated into region 3.
name: dtu10mw_step
description: DTU 10 MW baseline controller, uniform wind steps 6 to 14 m/s through rated
turbine: ../turbines/dtu10mw.yaml
controller: ../controllers/dtu10mw.yaml
duration_s: 540
control_step_s: 0.05
seed: 1
wind:
  type: steps
  initial: 6.0
  times_s: [60, 120, 180, 240, 300, 360, 420, 480]
  values: [7, 8, 9, 10, 11, 12, 13, 14]
