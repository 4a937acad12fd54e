# A damaged tower in turbulence: one DTU 10 MW, 11 m/s with TI 10 % (Kaimal, seeded), greedy,
# under a 450 kN thrust limit, for 10 minutes. What `farmsim study thrust-margin` sweeps.
name: dtu10mw_limit_turbulent
description: DTU 10 MW, 11 m/s TI 10 %, thrust limit 450 kN, 600 s
turbine: ../turbines/dtu10mw.yaml
controller: ../controllers/dtu10mw.yaml
duration_s: 600
control_step_s: 0.05
seed: 11
wind:
  type: turbulent
  mean_m_s: 11.0
  turbulence_intensity: 0.10
references:
  thrust_limit_n: 450.0e3
