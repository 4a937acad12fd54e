# NREL 5 MW reference turbine (Jonkman et al. 2009, NREL/TP-500-38060; ROSCO v2.10.3 example
# NREL5MW.yaml and DISCON.IN, Apache-2.0).
name: NREL 5 MW
source: Jonkman et al. 2009; NREL/ROSCO v2.10.3 Examples
air_density_kg_m3: 1.225
rotor:
  radius_m: 63.0
  hub_height_m: 90.0
  inertia_kg_m2: 38677040.613     # ROSCO tuning yaml rotor_inertia
drivetrain:
  gearbox_ratio: 97.0
  generator_inertia_kg_m2: 534.116
  generator_efficiency: 0.944
generator:
  rated_power_w: 5.0e6
  rated_generator_speed_rad_s: 122.91      # 1173.7 rpm
  min_generator_speed_rad_s: 70.162        # 670 rpm, start of region 2
  max_torque_n_m: 47402.91
  max_torque_rate_n_m_s: 40000.0           # ROSCO VS_MaxRat
  torque_time_constant_s: 0.02
pitch_actuator:
  min_pitch_deg: -5.0
  max_pitch_deg: 90.0
  max_rate_deg_s: 10.0
  natural_frequency_rad_s: 6.2832
  damping_ratio: 0.8
tower:
  # 350 t rotor-nacelle assembly plus a quarter of the 347.5 t tower.
  modal_mass_kg: 436865.0
  fore_aft_frequency_hz: 0.324    # Jonkman 2009, Table 9-1 (FAST 1st tower fore-aft)
  damping_ratio: 0.01
performance_table: nrel5mw_performance.csv
