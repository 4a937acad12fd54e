# Five DTU 10 MW in one row along x, 7 rotor diameters apart (D = 2 x 89.2 m = 178.4 m, so
# 1248.8 m), with the wind from the west (270 deg) blowing straight down the row: every turbine
# but the first sits in the wakes of all the turbines upstream of it.
name: row5_7d
description: 5 x DTU 10 MW in a row at 7 D, 9 m/s from 270 deg, TI 6 %, Gaussian wakes
turbine_library: ../turbines      # type names resolve to ../turbines/NAME.yaml (the default)
turbines:
  - {type: dtu10mw, x_m: 0.0, y_m: 0.0}
  - {type: dtu10mw, x_m: 1248.8, y_m: 0.0}
  - {type: dtu10mw, x_m: 2497.6, y_m: 0.0}
  - {type: dtu10mw, x_m: 3746.4, y_m: 0.0}
  - {type: dtu10mw, x_m: 4995.2, y_m: 0.0}
ambient:
  wind_speed_m_s: 9.0
  direction_deg: 270.0            # meteorological: from the west, blowing toward +x
  turbulence_intensity: 0.06
  shear_exponent: 0.0
  reference_height_m: -1          # -1: the hub height (FLORIS convention)
  air_density_kg_m3: 1.225
wake:
  velocity_model: gauss
  rotor_points: 3                 # 3 x 3 points per rotor, as FLORIS's default turbine grid
