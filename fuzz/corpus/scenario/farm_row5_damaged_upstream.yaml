# Five DTU 10 MW in a row at 7 D, 9 m/s from the west, under the farm controller. Farm demand:
# 70 % of the farm's available power at the start (computed by the controller, reported in the
# summary) plus 5 % of it times the grid regulation test signal. Turbine 1 is limited to 450 kN
# from t = 600 s: it is held at the reference that took it to its limit, so it gives what the
# limit allows (~3.2 MW here) whatever its share, and the others give the rest
# (hold_at_limit, farm_controller/dispatch/power_dispatcher.h).
name: farm_row5_damaged_upstream
description: 5 x DTU 10 MW row at 7 D, 9 m/s; demand 70 % + 5 % r(t) of the start's available power; T1 limited to 450 kN from 600 s
farm: ../farms/row5_7d.yaml
controller: ../controllers/dtu10mw.yaml
duration_s: 1200
control_step_s: 0.05
output_every: 4
seed: 1
wake_dynamics:
  wake_step_s: 1.0
  ct_filter_time_constant_s: 5.0
  advection_factor: 1.0
farm_controller:
  period_steps: 20          # dispatch every 1 s
  demand: {type: fraction_of_available, base_fraction: 0.70, amplitude_fraction: 0.05}
  dispatch:
    split: proportional
    redistribution: true
    hold_at_limit: true     # false: T1 is sent its share and falls out of its limit as it drifts
  health:
    - turbine: 1
      states: [{from_s: 600, thrust_limit_n: 450.0e3, label: damaged}]
