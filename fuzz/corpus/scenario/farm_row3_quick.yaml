# The default scenario of scripts/run: the multi-process co-simulation over DDS in a few seconds.
# Three DTU 10 MW in a row at 7 D, 9 m/s from the west, 120 s: turbine 1 derated to 4 MW at 30 s
# and thrust-limited to 450 kN from 60 s; the turbines behind it run greedy. (The wakes need
# about 140 s to carry the change downstream: farm_row5_derate_upstream shows that part.)
name: farm_row3_quick
description: 3 x DTU 10 MW row at 7 D, 9 m/s, 120 s; T1 derated to 4 MW at 30 s, limited to 450 kN at 60 s
farm: ../farms/row3_7d.yaml
controller: ../controllers/dtu10mw.yaml
duration_s: 120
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
      power_w: {type: steps, initial: 10.0e6, times_s: [30], values: [4.0e6]}
      thrust_limit_n: 450.0e3
      thrust_limit_from_s: 60
