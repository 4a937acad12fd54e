# Nine DTU 10 MW on a 3 x 3 grid at 5 D, 9 m/s from the west with 5 % coherent turbulence, under
# the farm controller (demand 70 % + 5 % r(t) of the start's available power). Two turbines of
# the front column, 1 and 7, are limited to 450 kN from t = 600 s; each is then held at the
# reference that took it to its limit and gives what the limit allows, the others the rest.
name: farm_grid3x3_two_damaged
description: 3 x 3 DTU 10 MW at 5 D, 9 m/s, TI 5 %; T1 and T7 limited to 450 kN from 600 s
farm: ../farms/grid3x3_5d.yaml
controller: ../controllers/dtu10mw.yaml
duration_s: 1200
control_step_s: 0.05
output_every: 4
seed: 33
wind:
  speed_m_s: {type: turbulent, turbulence_intensity: 0.05}
farm_controller:
  period_steps: 20
  demand: {type: fraction_of_available, base_fraction: 0.70, amplitude_fraction: 0.05}
  dispatch:
    split: proportional
    redistribution: true
    hold_at_limit: true
  health:
    - turbine: 1
      states: [{from_s: 600, thrust_limit_n: 450.0e3, label: damaged}]
    - turbine: 7
      states: [{from_s: 600, thrust_limit_n: 450.0e3, label: damaged}]
