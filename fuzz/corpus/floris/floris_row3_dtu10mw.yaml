# A FLORIS v4 input file, read as is by `load_farm_config` (detected by its farm: and
# flow_field: blocks): three DTU 10 MW in a row at 7 D (the first three turbines of row5_7d.yaml),
# 9 m/s from the west, TI 6 %, FLORIS "gauss" (the GCH extras off, as farmsim models it).
# FLORIS itself can run it from this folder (turbine_library_path is relative to the current
# folder there, and to this file here).
name: floris_row3_dtu10mw
description: Three DTU 10 MW in a row at 7 D, Gaussian wakes (GCH extras off)
floris_version: v4.0.0

logging:
  console:
    enable: true
    level: WARNING
  file:
    enable: false
    level: WARNING

solver:
  type: turbine_grid
  turbine_grid_points: 3

farm:
  layout_x: [0.0, 1248.8, 2497.6]
  layout_y: [0.0, 0.0, 0.0]
  turbine_type: [dtu10mw]         # one entry: every turbine is of this type
  turbine_library_path: floris_turbines

flow_field:
  air_density: 1.225
  reference_wind_height: -1       # the hub height
  turbulence_intensities: [0.06]
  wind_directions: [270.0]
  wind_shear: 0.0
  wind_speeds: [9.0]
  wind_veer: 0.0

wake:
  model_strings:
    combination_model: sosfs
    deflection_model: gauss
    turbulence_model: crespo_hernandez
    velocity_model: gauss
  enable_secondary_steering: false
  enable_yaw_added_recovery: false
  enable_transverse_velocities: false
  wake_deflection_parameters:
    gauss: {ad: 0.0, alpha: 0.58, bd: 0.0, beta: 0.077, dm: 1.0, ka: 0.38, kb: 0.004}
  wake_velocity_parameters:
    gauss: {alpha: 0.58, beta: 0.077, ka: 0.38, kb: 0.004}
    jensen: {we: 0.05}
  wake_turbulence_parameters:
    crespo_hernandez: {initial: 0.1, constant: 0.5, ai: 0.8, downstream: -0.32}
