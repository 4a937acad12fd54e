#include "plant/turbine/turbine_dynamics.h"

#include <algorithm>
#include <cmath>

namespace farm::plant {

namespace {
// Below these the aerodynamic formulas lose meaning; the model holds them at a floor instead of
// dividing by zero (a parked or reversed-flow rotor is outside this model's scope).
constexpr double kMinRelativeWind_m_s = 0.1;
constexpr double kMinRotorSpeed_rad_s = 1e-3;
}  // namespace

TurbineDynamics::TurbineDynamics(const core::TurbineConfig& config)
    : config_(config),
      inertia_kg_m2_(config.drivetrain_inertia_kg_m2()),
      half_rho_area_(0.5 * config.air_density_kg_m3 * config.rotor_area_m2()),
      stiffness_n_m_(config.tower.stiffness_n_m()),
      damping_n_s_m_(config.tower.damping_n_s_m()) {}

AeroLoads TurbineDynamics::aero(double rotor_speed_rad_s, double pitch_rad,
                                double relative_wind_m_s) const {
  AeroLoads a;
  const double v = std::max(relative_wind_m_s, kMinRelativeWind_m_s);
  const double omega = std::max(rotor_speed_rad_s, kMinRotorSpeed_rad_s);
  a.relative_wind_m_s = v;
  a.tip_speed_ratio = omega * config_.rotor.radius_m / v;
  a.cp = config_.performance->cp(pitch_rad, a.tip_speed_ratio);
  a.ct = config_.performance->ct(pitch_rad, a.tip_speed_ratio);
  a.aero_power_w = half_rho_area_ * v * v * v * a.cp;
  a.aero_torque_n_m = a.aero_power_w / omega;
  a.thrust_n = half_rho_area_ * v * v * a.ct;
  return a;
}

void TurbineDynamics::derivatives(const double* x, const TurbineInputs& u, double* xdot) const {
  using S = TurbineState;
  const double n = config_.drivetrain.gearbox_ratio;
  const AeroLoads a = aero(x[S::kRotorSpeed], x[S::kPitch], u.wind_m_s - x[S::kTowerTopVel]);

  xdot[S::kRotorSpeed] = (a.aero_torque_n_m - n * x[S::kGenTorque]) / inertia_kg_m2_;

  const auto& p = config_.pitch;
  const double theta_c = std::clamp(u.pitch_command_rad, p.min_pitch_rad, p.max_pitch_rad);
  const double wa = p.natural_frequency_rad_s;
  double theta_ddot =
      wa * wa * (theta_c - x[S::kPitch]) - 2.0 * p.damping_ratio * wa * x[S::kPitchRate];
  double theta_dot = x[S::kPitchRate];
  if ((theta_dot >= p.max_rate_rad_s && theta_ddot > 0) ||
      (theta_dot <= -p.max_rate_rad_s && theta_ddot < 0)) {
    theta_ddot = 0.0;
  }
  if ((x[S::kPitch] >= p.max_pitch_rad && theta_dot > 0) ||
      (x[S::kPitch] <= p.min_pitch_rad && theta_dot < 0)) {
    theta_dot = 0.0;
    // At a stop the actuator cannot push further: the rate decays back towards zero, and a
    // command pulling away from the stop acts at once.
    theta_ddot = x[S::kPitch] >= p.max_pitch_rad ? std::min(theta_ddot, -wa * x[S::kPitchRate])
                                                 : std::max(theta_ddot, -wa * x[S::kPitchRate]);
  }
  xdot[S::kPitch] = theta_dot;
  xdot[S::kPitchRate] = theta_ddot;

  const double tau_c = std::clamp(u.torque_command_n_m, 0.0, config_.generator.max_torque_n_m);
  xdot[S::kGenTorque] = (tau_c - x[S::kGenTorque]) / config_.generator.torque_time_constant_s;

  xdot[S::kTowerTopDisp] = x[S::kTowerTopVel];
  xdot[S::kTowerTopVel] =
      (a.thrust_n - damping_n_s_m_ * x[S::kTowerTopVel] - stiffness_n_m_ * x[S::kTowerTopDisp]) /
      config_.tower.modal_mass_kg;
}

TurbineOutputs TurbineDynamics::outputs(const double* x, const TurbineInputs& u) const {
  using S = TurbineState;
  TurbineOutputs o;
  const double n = config_.drivetrain.gearbox_ratio;
  o.rotor_speed_rad_s = x[S::kRotorSpeed];
  o.generator_speed_rad_s = n * x[S::kRotorSpeed];
  o.pitch_rad = x[S::kPitch];
  o.generator_torque_n_m = x[S::kGenTorque];
  o.electrical_power_w =
      config_.drivetrain.generator_efficiency * x[S::kGenTorque] * o.generator_speed_rad_s;
  o.tower_top_displacement_m = x[S::kTowerTopDisp];
  o.tower_base_moment_n_m = stiffness_n_m_ * x[S::kTowerTopDisp] * config_.rotor.hub_height_m;
  o.aero = aero(x[S::kRotorSpeed], x[S::kPitch], u.wind_m_s - x[S::kTowerTopVel]);
  return o;
}

std::array<double, TurbineState::kSize> TurbineDynamics::derivative_scales() const {
  const double omega_rated = config_.rated_rotor_speed_rad_s();
  const double tau_rated =
      config_.generator.rated_power_w /
      (config_.drivetrain.generator_efficiency * config_.generator.rated_generator_speed_rad_s);
  const double w_t = 2.0 * M_PI * config_.tower.frequency_hz;
  // Tower scale: the static deflection under a thrust of the rated torque's order, per period.
  const double x_ref =
      tau_rated * config_.drivetrain.gearbox_ratio / config_.rotor.radius_m / stiffness_n_m_;
  return {omega_rated,
          config_.pitch.max_rate_rad_s,
          config_.pitch.max_rate_rad_s * config_.pitch.natural_frequency_rad_s,
          config_.generator.max_torque_rate_n_m_s,
          x_ref * w_t,
          x_ref * w_t * w_t};
}

}  // namespace farm::plant
