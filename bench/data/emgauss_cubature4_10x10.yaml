# The steady-throughput benchmark's farm (bench/bench_wake.cpp, BM_*Steady*EmpiricalGauss*):
# a FLORIS v4 input, read as is by farmsim and by FLORIS (bench/floris_steady_throughput.py).
# 100 NREL 5 MW (FLORIS turbine library, inlined) in a 10 x 10 grid at 7 D x 5 D; the empirical
# Gaussian with wake-induced mixing (FLORIS examples/inputs/emgauss.yaml parameters) on a
# 4-point cubature grid; 8 m/s, TI 6 %; the benchmark sweeps 100 directions.
name: bench_emgauss_cubature4_10x10
description: 10 x 10 NREL 5 MW at 7 D x 5 D, empirical Gaussian with wake-induced mixing, 4-point cubature
floris_version: v4
logging:
  console: {enable: false, level: WARNING}
  file: {enable: false, level: WARNING}
solver: {type: turbine_cubature_grid, turbine_grid_points: 4}
farm:
  layout_x: [0.0, 881.16, 1762.32, 2643.48, 3524.64, 4405.8, 5286.96, 6168.12, 7049.28, 7930.44, 0.0,
    881.16, 1762.32, 2643.48, 3524.64, 4405.8, 5286.96, 6168.12, 7049.28, 7930.44, 0.0, 881.16, 1762.32,
    2643.48, 3524.64, 4405.8, 5286.96, 6168.12, 7049.28, 7930.44, 0.0, 881.16, 1762.32, 2643.48, 3524.64,
    4405.8, 5286.96, 6168.12, 7049.28, 7930.44, 0.0, 881.16, 1762.32, 2643.48, 3524.64, 4405.8, 5286.96,
    6168.12, 7049.28, 7930.44, 0.0, 881.16, 1762.32, 2643.48, 3524.64, 4405.8, 5286.96, 6168.12, 7049.28,
    7930.44, 0.0, 881.16, 1762.32, 2643.48, 3524.64, 4405.8, 5286.96, 6168.12, 7049.28, 7930.44, 0.0,
    881.16, 1762.32, 2643.48, 3524.64, 4405.8, 5286.96, 6168.12, 7049.28, 7930.44, 0.0, 881.16, 1762.32,
    2643.48, 3524.64, 4405.8, 5286.96, 6168.12, 7049.28, 7930.44, 0.0, 881.16, 1762.32, 2643.48, 3524.64,
    4405.8, 5286.96, 6168.12, 7049.28, 7930.44]
  layout_y: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 629.4, 629.4, 629.4, 629.4, 629.4, 629.4,
    629.4, 629.4, 629.4, 629.4, 1258.8, 1258.8, 1258.8, 1258.8, 1258.8, 1258.8, 1258.8, 1258.8, 1258.8,
    1258.8, 1888.2, 1888.2, 1888.2, 1888.2, 1888.2, 1888.2, 1888.2, 1888.2, 1888.2, 1888.2, 2517.6, 2517.6,
    2517.6, 2517.6, 2517.6, 2517.6, 2517.6, 2517.6, 2517.6, 2517.6, 3147.0, 3147.0, 3147.0, 3147.0, 3147.0,
    3147.0, 3147.0, 3147.0, 3147.0, 3147.0, 3776.4, 3776.4, 3776.4, 3776.4, 3776.4, 3776.4, 3776.4, 3776.4,
    3776.4, 3776.4, 4405.8, 4405.8, 4405.8, 4405.8, 4405.8, 4405.8, 4405.8, 4405.8, 4405.8, 4405.8, 5035.2,
    5035.2, 5035.2, 5035.2, 5035.2, 5035.2, 5035.2, 5035.2, 5035.2, 5035.2, 5664.6, 5664.6, 5664.6, 5664.6,
    5664.6, 5664.6, 5664.6, 5664.6, 5664.6, 5664.6]
  turbine_type:
  - turbine_type: nrel_5MW
    hub_height: 90.0
    rotor_diameter: 125.88
    TSR: 8.0
    operation_model: cosine-loss
    power_thrust_table:
      ref_air_density: 1.225
      ref_tilt: 5.0
      cosine_loss_exponent_tilt: 1.88
      cosine_loss_exponent_yaw: 1.88
      helix_a: 1.802
      helix_power_b: 0.004568
      helix_power_c: 1.629e-10
      helix_thrust_b: 0.001027
      helix_thrust_c: 1.378e-06
      peak_shaving_fraction: 0.2
      peak_shaving_TI_threshold: 0.1
      controller_dependent_turbine_parameters: {rated_rpm: 12.1, rotor_solidity: 0.05132, generator_efficiency: 0.944,
        rated_power: 5000.0, rotor_diameter: 126, beta: -0.45891, cd: 0.0040638, cl_alfa: 4.275049, cp_ct_data_file: demo_cp_ct_surfaces/nrel_5MW_demo_cp_ct_surface.npz}
      wind_speed: [0.0, 2.9, 3.0, 4.0, 5.0, 6.0, 7.0, 7.1, 7.2, 7.3, 7.4, 7.5, 7.6, 7.7, 7.8, 7.9, 8.0,
        9.0, 10.0, 10.1, 10.2, 10.3, 10.4, 10.5, 10.6, 10.7, 10.8, 10.9, 11.0, 11.1, 11.2, 11.3, 11.4,
        11.5, 11.6, 11.7, 11.8, 11.9, 12.0, 13.0, 14.0, 15.0, 16.0, 17.0, 18.0, 19.0, 20.0, 21.0, 22.0,
        23.0, 24.0, 25.0, 25.1, 50.0]
      power: [0.0, 0.0, 40.518011517569214, 177.67162506419703, 403.900880943964, 737.5889584824021, 1187.1774030611875,
        1239.245945375778, 1292.5184293723503, 1347.3213147477102, 1403.2573725578948, 1460.7011898730707,
        1519.6419125979983, 1580.174365096404, 1642.1103166918167, 1705.758292831, 1771.1659528893977,
        2518.553107505315, 3448.381605840943, 3552.140809000129, 3657.9545431794127, 3765.121299313842,
        3873.928844315059, 3984.4800226955504, 4096.582833096852, 4210.721306623712, 4326.154305853405,
        4443.395565353604, 4562.497934188341, 4683.419890251577, 4806.164748311019, 4929.931918769215,
        5000.0, 5000.0, 5000.0, 5000.0, 5000.0, 5000.0, 5000.0, 5000.0, 5000.0, 5000.0, 5000.0, 5000.0,
        5000.0, 5000.0, 5000.0, 5000.0, 5000.0, 5000.0, 5000.0, 5000.0, 0.0, 0.0]
      thrust_coefficient: [0.0, 0.0, 1.132034888, 0.999470963, 0.917697381, 0.860849503, 0.815371198,
        0.811614904, 0.807939328, 0.80443352, 0.800993851, 0.79768116, 0.794529244, 0.791495834, 0.788560434,
        0.787217182, 0.787127977, 0.785839257, 0.783812219, 0.783568108, 0.783328285, 0.781194418, 0.777292539,
        0.773464375, 0.769690236, 0.766001924, 0.762348072, 0.758760824, 0.755242872, 0.751792927, 0.748434131,
        0.745113997, 0.717806682, 0.672204789, 0.63831272, 0.610176496, 0.585456847, 0.563222111, 0.542912273,
        0.399312061, 0.310517829, 0.248633226, 0.203543725, 0.169616419, 0.143478955, 0.122938861, 0.106515296,
        0.093026095, 0.081648606, 0.072197368, 0.064388275, 0.057782745, 0.0, 0.0]
    multi_dimensional_cp_ct: false
flow_field:
  air_density: 1.225
  reference_wind_height: -1
  turbulence_intensities: [0.06]
  wind_directions: [270.0]
  wind_shear: 0.0
  wind_speeds: [8.0]
  wind_veer: 0.0
wake:
  model_strings: {combination_model: sosfs, deflection_model: empirical_gauss, turbulence_model: wake_induced_mixing,
    velocity_model: empirical_gauss}
  enable_secondary_steering: false
  enable_yaw_added_recovery: true
  enable_active_wake_mixing: false
  enable_transverse_velocities: false
  wake_deflection_parameters:
    empirical_gauss: {horizontal_deflection_gain_D: 3.0, vertical_deflection_gain_D: -1, deflection_rate: 22,
      mixing_gain_deflection: 0.0, yaw_added_mixing_gain: 0.0}
  wake_velocity_parameters:
    empirical_gauss:
      wake_expansion_rates: [0.023, 0.008]
      breakpoints_D: [10]
      sigma_0_D: 0.28
      smoothing_length_D: 2.0
      mixing_gain_velocity: 2.0
  wake_turbulence_parameters:
    wake_induced_mixing: {atmospheric_ti_gain: 0.0}
