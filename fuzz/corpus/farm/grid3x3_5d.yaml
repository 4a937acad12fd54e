# A 3 x 3 block of DTU 10 MW, 5 rotor diameters apart both ways (D = 178.4 m, so 892 m), with
# the wind from the west along the rows: three parallel rows of three, each row waking itself.
# Ids are row-major: turbines 1-3 are the row at y = 0 (west to east), 4-6 at y = 892 m, 7-9 at
# y = 1784 m.
name: grid3x3_5d
description: 3 x 3 DTU 10 MW at 5 D, 9 m/s from 270 deg, TI 5 %, Gaussian wakes
grid:
  type: dtu10mw                   # ../turbines/dtu10mw.yaml
  rows: 3                         # rows are stacked along y; each row runs along x
  columns: 3
  spacing_x_d: 5.0
  spacing_y_d: 5.0
  origin_x_m: 0.0
  origin_y_m: 0.0
ambient:
  wind_speed_m_s: 9.0
  direction_deg: 270.0
  turbulence_intensity: 0.05
  shear_exponent: 0.0
  reference_height_m: -1
  air_density_kg_m3: 1.225
wake:
  velocity_model: gauss
  rotor_points: 3
