name: broken
turbine: ../turbines/nrel5mw.yaml
controller: ../controllers/nrel5mw.yaml
duration_s: -1
control_step_s: 0.05
seed: 1
wind: {type: constant, value: 9}
