# NREL 5 MW with its baseline controller, wind steps through rated (11.4 m/s).
name: nrel5mw_step
description: NREL 5 MW baseline controller, uniform wind steps 8 to 16 m/s
turbine: ../turbines/nrel5mw.yaml
controller: ../controllers/nrel5mw.yaml
duration_s: 300
control_step_s: 0.05
seed: 1
wind:
  type: steps
  initial: 8.0
  times_s: [60, 120, 180, 240]
  values: [10, 12, 14, 16]
