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
  air_den