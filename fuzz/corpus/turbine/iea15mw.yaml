# IEA 15 MW reference turbine, monopile (Gaertner et al. 2020, NREL/TP-5000-75698; ROSCO v2.10.3
# example IEA15MW.yaml and IEA-15-240-RWT-Monopile_DISCON.IN, Apache-2.0). Direct drive.
name: IEA 15 MW
source: Gaertner et al. 2020; NREL/ROSCO v2.10.3 Examples
air_density_kg_m3: 1.225
rotor:
  radius_m: 120.97                # ROSCO WE_BladeRadius
  hub_height_m: 150.0
  inertia_kg_m2: 310619488.0      # ROSCO tuning yaml rotor_inertia
drivetrain:
  gearbox_ratio: 1.0
  generator_inertia_kg_m2: 1836784.0   # WE_Jtot - rotor inertia
  generator_efficiency: 0.95756        # VS_GenEff
generator:
  rated_power_w: 15.0e6
  rated_generator_speed_rad_s: 0.79168     # 7.56 rpm
  min_generator_speed_rad_s: 0.5236        # 5.0 rpm
  max_torque_n_m: 21765400.0               # VS_MaxTq
  max_torque_rate_n_m_s: 4.5e6
  torque_time_constant_s: 0.02
pitch_actuator:
  min_pitch_deg: -5.0
  max_pitch_deg: 90.0
  max_rate_deg_s: 2.0             # PC_MaxRat 0.0349 rad/s
  natural_frequency_rad_s: 6.2832
  damping_ratio: 0.8
tower:
  # 1033 t rotor-nacelle assembly plus a quarter of the 860 t tower.
  modal_mass_kg: 1248000.0
  fore_aft_frequency_hz: 0.17     # monopile first fore-aft mode (Gaertner 2020: 0.17 Hz)
  damping_ratio: 0.01
performance_table: iea15mw_performance.csv
