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
  rated_generator_sp