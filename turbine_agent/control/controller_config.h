#pragma once
// ControllerConfig: gains and limits of a turbine's controllers (configs/controllers/NAME.yaml).
//
// The baseline part mirrors the ROSCO DISCON quantities it comes from (names in the comments of
// the YAML files). Generator limits (maximum torque and torque rate, rated power and speed) are
// the turbine's and come from its TurbineConfig, so they are not repeated here.
#include <filesystem>
#include <string>
#include <vector>

#include "core/turbine/turbine_config.h"
#include "turbine_agent/control/thrust_loop_design.h"
#include "turbine_agent/control/torque_law.h"

namespace farm::control {

struct SpeedFilterConfig {
  double corner_frequency_rad_s = 0;  // ROSCO F_LPFCornerFreq
  double damping_ratio = 0;           // ROSCO F_LPFDamping (second-order filter)
};

struct TorqueControlConfig {
  double region2_gain_n_m_s2 = 0;            // VS_Rgn2K
  double cut_in_generator_speed_rad_s = 0;   // Jonkman VS_CtInSp
  double region2_generator_speed_rad_s = 0;  // Jonkman VS_Rgn2Sp (= turbine minimum speed)
  double rated_speed_fraction = 0.99;        // VS_RtGnSp / rated
  double slip = 0.10;                        // VS_SlPc / 100
};

struct PitchControlConfig {
  double fine_pitch_rad = 0;    // PC_FinePit
  double switch_pitch_rad = 0;  // PC_Switch: above fine + switch the torque law is region 3
  double max_pitch_rad = 0;     // PC_MaxPit
  double max_rate_rad_s = 0;    // PC_MaxRat
  double setpoint_generator_speed_rad_s = 0;  // PC_RefSpd
  std::vector<double> schedule_pitch_rad;     // PC_GS_angles
  std::vector<double> kp_s;                   // PC_GS_KP
  std::vector<double> ki;                     // PC_GS_KI
};

// APC-pitch down-regulator.
struct DownRegulatorConfig {
  double speed_reference_corner_frequency_rad_s = 0;  // LPF of omega_ref(P_dem)
  // Pitch-PI gains while down-regulated: placed at the operating point for this speed loop
  // (operating_point_pitch_gains.h) when set, else the region-3 schedule of `pitch`.
  bool operating_point_gains = false;
  double pitch_damping_ratio = 0;            // ROSCO zeta_pc
  double pitch_natural_frequency_rad_s = 0;  // ROSCO omega_pc
  double max_gain_factor = 1;  // caps |K_P|, |K_I| at this times the schedule's largest
  // w_n lowered until the placed speed loop (speed filter, actuator, step) keeps this margin
  double pitch_min_phase_margin_deg = 30;
};

// I&I estimator gains (see ii_wind_speed_estimator.h for the tuning rule).
struct WindEstimatorConfig {
  double gamma_m_rad = 0;
  double beta_m_rad_s = 0;
};

// Thrust estimation and the switching thrust controller of the seed paper.
struct ThrustControlConfig {
  double calibration = 1.0;          // F_hat scale (paper's Remark on bias)
  std::string model = "identified";  // identified: feed-forward + the schedule; paper: its design
  FirstOrderModel identified;        // from `farmsim identify` on our plant
  FirstOrderModel paper;             // the seed paper's A = 0.067625, B = 0.625
  double damping_ratio = 0.7;        // zeta of the designed closed loop
  double min_demanded_power_w = 0;   // P_dem never goes below this (anti-windup bound)
  double thrust_margin = 0;          // fraction of F_ref the loop tracks below the limit
  bool feedforward = true;           // P_ff from the steady thrust map (identified design only)
  double feedforward_corner_frequency_rad_s = 0.20944;  // its low-pass filter
  // Gains of the identified design, scheduled on the estimated wind (farmsim identify
  // --write-schedule designs them):
  // linear between the points, held flat outside.
  std::vector<double> schedule_wind_m_s;
  std::vector<double> schedule_kp_w_per_n;
  std::vector<double> schedule_ki_w_per_n_s;

  const FirstOrderModel& design_model() const { return model == "paper" ? paper : identified; }
};

struct ControllerConfig {
  std::string name;
  std::filesystem::path file;
  SpeedFilterConfig speed_filter;
  TorqueControlConfig torque;
  PitchControlConfig pitch;
  DownRegulatorConfig down_regulator;
  WindEstimatorConfig wind_estimator;
  ThrustControlConfig thrust;
};

// The torque law of a controller config on a turbine (throws std::invalid_argument if they are
// inconsistent; load_controller_config has already checked that).
TorqueLaw make_torque_law(const ControllerConfig& config, const core::TurbineConfig& turbine);

// Reads and validates the file against the turbine it will control (e.g. fine pitch inside the
// actuator's range). Errors are core::ConfigError naming the file and key.
ControllerConfig load_controller_config(const std::filesystem::path& file,
                                        const core::TurbineConfig& turbine);

}  // namespace farm::control
