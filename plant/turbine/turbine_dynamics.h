#pragma once
// TurbineDynamics: the continuous-time model of one turbine (a Drake-style leaf system).
//
// States (SI, per turbine, kStateSize doubles, laid out so that N turbines stack in one vector):
//   omega_r     rotor speed [rad/s] (rigid drivetrain, low-speed shaft)
//   theta       collective blade pitch [rad]
//   theta_dot   pitch rate [rad/s]
//   tau_g       generator torque [N m] (high-speed shaft)
//   x_t         tower-top fore-aft displacement [m] (downwind positive)
//   x_t_dot     tower-top fore-aft velocity [m/s]
//
// Equations:
//   J d(omega_r)/dt = tau_a - N tau_g,         J = J_rotor + N^2 J_gen
//   tau_a = 1/2 rho pi R^2 v_rel^3 Cp(theta, lambda) / omega_r,  lambda = omega_r R / v_rel
//   F_T   = 1/2 rho pi R^2 v_rel^2 Ct(theta, lambda),            v_rel = v - x_t_dot
//   pitch actuator (2nd order):  theta_ddot = w_a^2 (theta_c - theta) - 2 zeta_a w_a theta_dot,
//     with |theta_dot| <= rate_max (acceleration cut at the rate limit) and theta held inside
//     [theta_min, theta_max] (velocity cut at the position stops);
//   generator torque lag:        d(tau_g)/dt = (sat(tau_c) - tau_g) / T_g;
//   tower fore-aft mode:         m x_ddot + c x_dot + k x = F_T,  k = m (2 pi f)^2, c = 2 zeta m 2
//   pi f. The tower-top velocity enters v_rel, which gives the rotor's aerodynamic damping of the
//   tower.
// Outputs: electrical power P = eta tau_g N omega_r; tower-base fore-aft moment
//   M_yt = k x_t h_hub (the elastic shear at the tower top times the hub height; equals F_T h_hub
//   at steady state; gravity and the mass of the tower itself are left out).
#include <array>

#include "core/turbine/turbine_config.h"

namespace farm::plant {

struct TurbineState {
  enum Index { kRotorSpeed = 0, kPitch, kPitchRate, kGenTorque, kTowerTopDisp, kTowerTopVel };
  static constexpr int kSize = 6;
};

struct TurbineInputs {
  double wind_m_s = 0;  // rotor-effective wind at the rotor (free stream, before x_dot)
  double pitch_command_rad = 0;
  double torque_command_n_m = 0;  // HSS
};

struct AeroLoads {
  double relative_wind_m_s = 0;
  double tip_speed_ratio = 0;
  double aero_torque_n_m = 0;  // LSS
  double thrust_n = 0;
  double aero_power_w = 0;
  double cp = 0;
  double ct = 0;
};

struct TurbineOutputs {
  double rotor_speed_rad_s = 0;
  double generator_speed_rad_s = 0;
  double pitch_rad = 0;
  double generator_torque_n_m = 0;
  double electrical_power_w = 0;
  double tower_top_displacement_m = 0;
  double tower_base_moment_n_m = 0;
  AeroLoads aero;
};

class TurbineDynamics {
 public:
  explicit TurbineDynamics(const core::TurbineConfig& config);

  // x and xdot point at kSize doubles.
  void derivatives(const double* x, const TurbineInputs& u, double* xdot) const;
  AeroLoads aero(double rotor_speed_rad_s, double pitch_rad, double relative_wind_m_s) const;
  TurbineOutputs outputs(const double* x, const TurbineInputs& u) const;
  // Typical size of each state's rate of change, to judge how small a derivative is.
  std::array<double, TurbineState::kSize> derivative_scales() const;

  const core::TurbineConfig& config() const { return config_; }
  double drivetrain_inertia_kg_m2() const { return inertia_kg_m2_; }

 private:
  core::TurbineConfig config_;
  double inertia_kg_m2_;
  double half_rho_area_;
  double stiffness_n_m_;
  double damping_n_s_m_;
};

}  // namespace farm::plant
