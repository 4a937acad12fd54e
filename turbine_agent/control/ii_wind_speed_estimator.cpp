#include "turbine_agent/control/ii_wind_speed_estimator.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace farm::control {

IiWindSpeedEstimator::IiWindSpeedEstimator(Parameters p)
    : p_(std::move(p)),
      half_rho_area_(0.5 * p_.air_density_kg_m3 * std::numbers::pi * p_.rotor_radius_m *
                     p_.rotor_radius_m) {
  if (!(p_.gamma_m_rad >= 0) || !(p_.beta_m_rad_s > 0)) {
    throw std::invalid_argument("IiWindSpeedEstimator: need gamma >= 0 and beta > 0");
  }
  if (!(p_.dt_s > 0) || !(p_.drivetrain_inertia_kg_m2 > 0) || !p_.performance) {
    throw std::invalid_argument("IiWindSpeedEstimator: need dt, inertia and a Cp surface");
  }
}

void IiWindSpeedEstimator::initialise(double wind_m_s, double rotor_speed_rad_s) {
  state_.omega_hat_rad_s = rotor_speed_rad_s;
  state_.error_integral_rad = wind_m_s / p_.beta_m_rad_s;  // so that v_hat(0) = wind_m_s
  state_.wind_m_s = wind_m_s;
}

double IiWindSpeedEstimator::aero_torque_n_m(double v, double omega, double pitch) const {
  const double tsr = omega * p_.rotor_radius_m / v;
  const double cp = std::max(p_.performance->cp(pitch, tsr), 0.0);
  return half_rho_area_ * v * v * v * cp / omega;
}

double IiWindSpeedEstimator::torque_sensitivity_n_m_per_m_s(double v, double omega,
                                                            double pitch) const {
  const double h = 1e-4 * v;
  return (aero_torque_n_m(v + h, omega, pitch) - aero_torque_n_m(v - h, omega, pitch)) / (2 * h);
}

double IiWindSpeedEstimator::step(const Inputs& in) {
  if (!std::isfinite(in.rotor_speed_rad_s) || !std::isfinite(in.generator_torque_n_m) ||
      !std::isfinite(in.pitch_rad) || in.rotor_speed_rad_s <= 0) {
    ++state_.rejected_inputs;
    return state_.wind_m_s;
  }
  const double tau_a = aero_torque_n_m(state_.wind_m_s, in.rotor_speed_rad_s, in.pitch_rad);
  const double omega_hat =
      state_.omega_hat_rad_s +
      p_.dt_s * (tau_a - p_.gearbox_ratio * in.generator_torque_n_m) / p_.drivetrain_inertia_kg_m2;
  const double e = in.rotor_speed_rad_s - omega_hat;
  const double integral = state_.error_integral_rad + p_.dt_s * e;
  const double v = p_.gamma_m_rad * e + p_.beta_m_rad_s * integral;
  if (!(v > 0.0) || v > p_.max_wind_m_s) {
    ++state_.rejected_inputs;  // estimate left the physical range: keep the last one
    return state_.wind_m_s;
  }
  state_.omega_hat_rad_s = omega_hat;
  state_.error_integral_rad = integral;
  state_.wind_m_s = v;
  return v;
}

}  // namespace farm::control
