# Baseline (ROSCO-like) controller for the IEA 15 MW RWT (monopile).
# From NREL/ROSCO Examples/Test_Cases/IEA-15-240-RWT/IEA-15-240-RWT-Monopile/
# IEA-15-240-RWT-Monopile_DISCON.IN (written by the ROSCO 2.10.0 tuning of IEA15MW.yaml;
# Apache-2.0, NREL/ROSCO), in the layout of scripts/import_rosco_discon.py; ROSCO DISCON quantities
# named in the comments. The repository's tests/data/rosco holds the Cp/Ct/Cq tables of the three
# turbines only (Cp_Ct_Cq.IEA15MW.txt), not a DISCON file. Direct drive: HSS = LSS.
name: IEA 15 MW baseline
source: NREL/ROSCO IEA-15-240-RWT-Monopile_DISCON.IN (ROSCO 2.10.0 tuning)
speed_filter:
  corner_frequency_rad_s: 1.0081   # F_LPFCornerFreq
  damping_ratio: 0.7               # F_LPFDamping (second-order filter)
torque:
  # VS_Rgn2K is 3.54307e7 (TSR 9 at Cp max, used by ROSCO's TSR tracking, VS_ControlMode 2): with
  # it K omega^2 passes rated torque below rated speed, leaving no Jonkman region 2.5. 85 % of
  # it starts region 2.5 (10 % slip) at 99 % of the rated speed.
  region2_gain_n_m_s2: 3.0e7
  cut_in_generator_speed_rad_s: 0.34907  # Jonkman VS_CtInSp: 2/3 of VS_MinOMSpd, as the DTU's
  region2_generator_speed_rad_s: 0.5236  # Jonkman VS_Rgn2Sp = VS_MinOMSpd (5 rpm)
  rated_speed_fraction: 0.99             # Jonkman VS_RtGnSp / rated speed
  region25_slip: 0.10                    # Jonkman VS_SlPc = 10 %
pitch:
  fine_pitch_deg: 0                # PC_FinePit
  switch_pitch_deg: 1              # PC_Switch 0.01745 rad
  max_pitch_deg: 89.954            # PC_MaxPit 1.57 rad
  max_rate_deg_s: 1.9996           # PC_MaxRat 0.0349 rad/s
  setpoint_generator_speed_rad_s: 0.79168  # PC_RefSpd
  gain_schedule:
    pitch_rad: [0.064, 0.091, 0.111, 0.129, 0.145, 0.160, 0.174, 0.187, 0.199, 0.211, 0.222, 0.233, 0.244, 0.254, 0.264, 0.274, 0.284, 0.293, 0.303, 0.312, 0.321, 0.330, 0.338, 0.347, 0.355, 0.364, 0.372, 0.380, 0.388, 0.396]   # PC_GS_angles
    kp_s: [-1.157, -0.9977, -0.8670, -0.7575, -0.6646, -0.5848, -0.5153, -0.4544, -0.4006, -0.3527, -0.3097, -0.2710, -0.2359, -0.2040, -0.1748, -0.1480, -0.1234, -0.1006, -0.07948, -0.05986, -0.04159, -0.02452, -0.008545, 0.006441, 0.02053, 0.03379, 0.04630, 0.05812, 0.06931, 0.07991]   # PC_GS_KP
    ki: [-0.1207, -0.1090, -0.09930, -0.09121, -0.08433, -0.07842, -0.07328, -0.06878, -0.06479, -0.06125, -0.05807, -0.05520, -0.05261, -0.05024, -0.04808, -0.04610, -0.04428, -0.04259, -0.04103, -0.03958, -0.03823, -0.03696, -0.03578, -0.03467, -0.03363, -0.03265, -0.03172, -0.03085, -0.03002, -0.02924]   # PC_GS_KI

# --- Seed-paper controller (not from DISCON) ---
down_regulator:
  # LPF of the APC speed reference omega_ref(P_dem) (ROSCO F_VSRefSpdCornerFreq, 0.20944 rad/s)
  speed_reference_corner_frequency_rad_s: 0.20944
  # Pitch-PI gains while down-regulated, placed at the operating point with ROSCO's pitch tuning
  # targets (IEA15MW.yaml of the ROSCO tuning: zeta_pc 1.0, omega_pc 0.2 rad/s).
  # With its 1.0081 rad/s speed filter and the 1 Hz actuator the placed loop keeps 35.6 deg of
  # phase margin at 0.2 rad/s, above min_phase_margin_deg: placed as configured.
  pitch_gains:
    damping_ratio: 1.0
    natural_frequency_rad_s: 0.2
    min_phase_margin_deg: 30
wind_speed_estimator:
  # I&I with integral correction (Liu et al. 2022). `farmsim tune-estimator` at 9 m/s (greedy):
  # k_v = 5.035e6 N m/(m/s), J = 3.125e8 kg m^2; w = 0.39 rad/s, zeta = 0.78 as the DTU's.
  gamma_m_rad: 37.75
  beta_m_rad_s: 9.439
thrust_control:
  calibration: 1.0            # F_hat scale (paper's Remark on a bias); 1 = the Ct table as is
  model: identified           # design K(s) on: identified (our plant) | paper
  identified:                 # farmsim identify --turbine iea15mw --from-w 4e6 --to-w 5e6 (9 m/s):
    a_n_per_w_s: 0.0547206    # the paper's first-order form (R^2 0.91); DC gain 155.4 kN/MW,
    b_per_s: 0.352091         # tau 2.84 s. The schedule below is what the loop uses
  paper:                      # seed paper: A = 0.067625 N/(W s), B = 0.625 1/s
    a_n_per_w_s: 0.067625
    b_per_s: 0.625
  damping_ratio: 0.7          # zeta; K_P = 0, w_n = B/(2 zeta), K_I = w_n^2/A
  min_demanded_power_w: 1.5e6  # P_dem floor (anti-windup bound of the thrust loop), 10 % rated
  thrust_margin: 0.03         # fraction of the limit tracked below it
  feedforward: true           # P_dem for the limit at the estimated wind (steady thrust map)
  # PI on top of the feed-forward, scheduled on the estimated wind. Designed by
  # `farmsim identify --turbine iea15mw.yaml --controller iea15mw.yaml
  #  --from-wind 6 --to-wind 13 --levels 3 --no-chirp --max-sensitivity 1.4
  #  --write-schedule FILE`: at each wind
  # the highest crossover with GM >= 9.0 dB, PM >= 50.0 deg, Ms <= 1.40 and
  # no crossover above the down-regulated pitch loop's w_n at its 3 powers.
  # Smallest margins over the grid with this schedule: GM 11.4 dB, PM 52.4 deg,
  # Ms 1.40. The default ceiling Ms <= 1.7 gave K_P 2.28, K_I 1.0 W/(N s) at 11 m/s (Ms 1.62 near
  # the available power): a limit switched on there from rated speed undershoots to 0.37 F_ref
  # while the rotor slows, the integral winds P_dem up meanwhile, and the thrust then peaks at
  # 1.078 F_ref, 6.9 s above 1.02 F_ref (from derated: 1.039, 5.05 s); with this schedule both
  # stay within 2 s. Per wind (GM dB, PM deg, crossover rad/s):
  #    6.0 m/s:  38.1,  52.4, 0.159
  #    7.0 m/s:  36.2,  58.1, 0.115
  #    8.0 m/s:  39.3,  61.6, 0.068
  #    9.0 m/s:  41.0,  70.7, 0.056
  #   10.0 m/s:  23.9,  84.2, 0.049
  #   11.0 m/s:  15.1,  93.4, 0.060
  #   12.0 m/s:  11.4,  88.0, 0.071
  #   13.0 m/s:  13.2,  85.5, 0.107
  schedule:
    wind_m_s: [6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0]
    kp_w_per_n: [2.95, 2.95, 1.762, 1.361, 1.361, 2.28, 2.28, 2.28]
    ki_w_per_n_s: [0.3162, 0.4217, 0.4217, 0.4217, 0.4217, 0.5623, 0.7499, 1.334]
