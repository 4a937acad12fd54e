# The real-time fault scenario (`farmsim run --real-time`, tests/faults/): three DTU 10 MW
# in a row at 7 D, 9 m/s from the west, 60 s, under the farm controller with a constant demand of
# 70 % of the farm's available power at the start. Turbine 1 (upstream) has a damaged tower and a
# 450 kN thrust limit from the start: it runs in thrust tracking, held at what its limit allows,
# and the two behind it give the rest. The fault tests kill and restart its agent, the farm
# controller or the plant; the turbines' local safe mode holds min(last demand, 50 % rated).
name: farm_row3_faults
description: 3 x DTU 10 MW row at 7 D, 9 m/s, 60 s real time; demand 70 % of available; T1 limited to 450 kN
farm: ../farms/row3_7d.yaml
controller: ../controllers/dtu10mw.yaml
duration_s: 60
control_step_s: 0.05
output_every: 2
seed: 1
wake_dynamics:
  wake_step_s: 1.0
  ct_filter_time_constant_s: 5.0
  advection_factor: 1.0
farm_controller:
  period_steps: 20          # dispatch every 1 s
  demand: {type: fraction_of_available, base_fraction: 0.70, amplitude_fraction: 0.0}
  dispatch:
    split: proportional
    redistribution: true
    hold_at_limit: true
  health:
    - turbine: 1
      states: [{from_s: 0, thrust_limit_n: 450.0e3, label: damaged}]
real_time:
  agent_hold_time_s: 1.0    # commands missing 1 s: the turbine's local safe mode
  safe_power_fraction: 0.5  # safe mode: min(last P_dem, 5 MW)
  start_lead_s: 2.0
  recorder_grace_s: 1.0
