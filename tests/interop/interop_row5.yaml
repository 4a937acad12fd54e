# The scenario of the interop.farmsim_* tests (tests/interop/run_interop_test.py): a short run of
# configs/scenarios/farm_row5_derate_upstream.yaml (five DTU 10 MW in a row at 7 D, 9 m/s), with
# its events moved early so that 20 s see them: turbine 1 derated to 4 MW at 5 s and limited to
# 450 kN from 10 s (ThrustLim_kN goes from inf to 450, the thrust loop closes).
name: interop_row5
description: 5 x DTU 10 MW row at 7 D, 9 m/s, 20 s; T1 derated to 4 MW at 5 s, limited to 450 kN at 10 s
farm: ../../configs/farms/row5_7d.yaml
controller: ../../configs/controllers/dtu10mw.yaml
duration_s: 20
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
      power_w: {type: steps, initial: 10.0e6, times_s: [5], values: [4.0e6]}
      thrust_limit_n: 450.0e3
      thrust_limit_from_s: 10
