# DTU 10 MW with its baseline controller in rotor-effective Kaimal turbulence around rated.
name: dtu10mw_turbulent
description: DTU 10 MW baseline controller, 11 m/s, TI 10 %, 600 s
turbine: ../turbines/dtu10mw.yaml
controller: ../controllers/dtu10mw.yaml
duration_s: 600
control_step_s: 0.05
seed: 20261213
wind:
  type: turbulent
  mean_m_s: 11.0
  turbulence_intensity: 0.10
