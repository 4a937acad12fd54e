# DTU 10 MW Reference Wind Turbine as a FLORIS v4 turbine (steady power and thrust curves).
# Source: tests/data/pywake/DTU10MW_power_ct_curve_PyWake.csv (a copy), itself from
# DTUWindEnergy/PyWake py_wake/examples/data/dtu10mw/__init__.py (commit 708d0cf4), which cites
# Bak et al. 2013, DTU Wind Energy Report-I-0092, Table 3.5 (HAWCStab2 operational data).
#
# power: the CSV's power_elec_kW column, i.e. PyWake's mechanical (aerodynamic) table x 0.94.
# FLORIS reports the table's `power` as the turbine's output power (its own library tables
# plateau at the electrical rating, e.g. 5000 kW for the NREL 5 MW), and the mechanical column
# plateaus at ~10.64 MW, above the 10 MW rating of ../../turbines/dtu10mw.yaml
# (generator.rated_power_w). The electrical column plateaus at ~10.0 MW. Below rated it is 6 %
# under the aerodynamic power; our dynamics model (generator_efficiency 1.0, as in ROSCO/OpenFAST)
# puts out the aerodynamic power there, so steady FLORIS-table power and dynamic power differ by
# that 6 % below rated.
# thrust_coefficient: the CSV's ct column, unchanged. Outside 4..25 m/s FLORIS gives power 0 and
# Ct 0.0001; PyWake's idle Ct (0.059) is not carried over.
# rotor_diameter: 178.4 m = 2 x 89.2 m, the radius of ../../turbines/dtu10mw.yaml (ROSCO
# WE_BladeRadius, ElastoDyn TipRad), so both descriptions of this turbine have one rotor. Bak
# and PyWake quote 178.3 m; the 0.06 % difference is below the accuracy of the wake models.
turbine_type: dtu10mw
hub_height: 119.0
rotor_diameter: 178.4
TSR: 7.5                          # DTU design TSR (Bak 2013); informational in FLORIS
operation_model: cosine-loss
power_thrust_table:
  ref_air_density: 1.225          # Bak 2013 operational data
  ref_tilt: 5.0                   # DTU 10 MW shaft tilt
  cosine_loss_exponent_yaw: 1.88  # FLORIS default
  cosine_loss_exponent_tilt: 1.88
  # CSV columns wind_mps -> wind_speed [m/s], power_elec_kW -> power [kW], ct -> thrust_coefficient
  wind_speed: [4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25]
  power: [263.4, 751.2, 1440.7, 2355.7, 3506.9, 4993.1, 6849.3, 9116.4, 10000.8, 10009.6, 10000.9, 10042.7, 10003.5, 10001.6, 10001.5, 10013.6, 10007.4, 10005.4, 10002.7, 10001.1, 10005.0, 9997.6]
  thrust_coefficient: [0.923, 0.919, 0.904, 0.858, 0.814, 0.814, 0.814, 0.814, 0.577, 0.419, 0.323, 0.259, 0.211, 0.175, 0.148, 0.126, 0.109, 0.095, 0.084, 0.074, 0.066, 0.059]
