# DTU 10 MW Reference Wind Turbine (land-based rotor-nacelle assembly on its reference tower).
# Sources (see ../../docs/sources.md): NREL/ROSCO DTU10MW tuning yaml and DISCON.IN
# (Tune_Cases/DTU10MW.yaml @ 9646dbda, parameter_files/DTU10MW/DISCON.IN, Apache-2.0);
# Bak et al. 2013, DTU Wind Energy Report-I-0092 (geometry, masses, tower frequency).
name: DTU 10 MW RWT
source: NREL/ROSCO DTU10MW.yaml + DISCON.IN; Bak et al. 2013
air_density_kg_m3: 1.225          # ROSCO WE_RhoAir
rotor:
  radius_m: 89.2                  # ROSCO WE_BladeRadius, ElastoDyn TipRad
  hub_height_m: 119.0
  inertia_kg_m2: 156348032.208    # ROSCO tuning yaml rotor_inertia (ElastoDyn .sum)
drivetrain:
  gearbox_ratio: 50.0
  generator_inertia_kg_m2: 1500.5 # HSS; J_rotor + N^2 J_gen = 160 099 282 kg m^2 = ROSCO WE_Jtot
  generator_efficiency: 1.0       # as in the ROSCO/OpenFAST model (the DTU report quotes 94 %)
generator:
  rated_power_w: 10.0e6
  rated_generator_speed_rad_s: 50.265      # 9.6 rpm rotor (PC_RefSpd)
  min_generator_speed_rad_s: 31.416        # 6.0 rpm rotor, the DTU design minimum
  max_torque_n_m: 218840.14722             # VS_MaxTq, 1.1 x rated
  max_torque_rate_n_m_s: 5.0e6             # VS_MaxRat
  torque_time_constant_s: 0.02             # converter lag
pitch_actuator:
  min_pitch_deg: -1.0             # lower edge of the performance table
  max_pitch_deg: 90.0
  max_rate_deg_s: 10.0            # PC_MaxRat 0.1745 rad/s
  natural_frequency_rad_s: 6.2832 # 1 Hz second-order actuator
  damping_ratio: 0.8
tower:
  # Tower-top equivalent mass: rotor-nacelle assembly (3 x 41.7 t blades + 105.5 t hub +
  # 446.0 t nacelle = 676.7 t) plus a quarter of the 628.4 t tower.
  modal_mass_kg: 833800.0
  fore_aft_frequency_hz: 0.25     # first fore-aft mode (DTU report: 0.25 Hz)
  damping_ratio: 0.019            # ElastoDyn TwrFADmp 1.9 % of critical
performance_table: dtu10mw_performance.csv
