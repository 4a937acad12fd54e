# Five DTU 10 MW in a row at 7 D, 9 m/s from the west. Turbines 2 to 5 run greedy (their power
# references, the rated power, are above what the wind offers). Turbine 1 is greedy until
# t = 300 s, then derated to 4 MW, and from t = 600 s its thrust is limited to 450 kN, which
# derates it further: its weaker wake lifts the wind, and the power, at the turbines behind it.
name: farm_row5_derate_upstream
description: 5 x DTU 10 MW row at 7 D, 9 m/s; T1 derated to 4 MW at 300 s, limited to 450 kN at 600 s
farm: ../farms/row5_7d.yaml
controller: ../controllers/dtu10mw.yaml
duration_s: 900
control_step_s: 0.05
output_every: 2
seed: 1
wake_dynamics:
  wake_step_s: 1.0
  ct_filter_time_constant_s: 5.0
  advection_factor: 1.0
wind:
  speed_m_s: 9.0
  direction_deg: 270.0
references:
  turbines:
    - id: 1
      power_w: {type: steps, initial: 10.0e6, times_s: [300], values: [4.0e6]}
      thrust_limit_n: 450.0e3
      thrust_limit_from_s: 600
