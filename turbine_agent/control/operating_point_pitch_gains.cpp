#include "turbine_agent/control/operating_point_pitch_gains.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace farm::control {

OperatingPointPitchGains::OperatingPointPitchGains(Parameters p)
    : p_(std::move(p)),
      half_rho_area_(0.5 * p_.air_density_kg_m3 * std::numbers::pi * p_.rotor_radius_m *
                     p_.rotor_radius_m) {
  if (!p_.performance) throw std::invalid_argument("OperatingPointPitchGains: no performance");
  if (!(p_.drivetrain_inertia_kg_m2 > 0) || !(p_.gearbox_ratio > 0) ||
      !(p_.generator_efficiency > 0) || !(p_.rotor_radius_m > 0)) {
    throw std::invalid_argument("OperatingPointPitchGains: turbine parameters must be > 0");
  }
  if (!(p_.damping_ratio > 0) || !(p_.natural_frequency_rad_s > 0)) {
    throw std::invalid_argument("OperatingPointPitchGains: zeta and w_n must be > 0");
  }
  if (!(p_.max_kp_s > 0) || !(p_.max_ki > 0)) {
    throw std::invalid_argument("OperatingPointPitchGains: gain caps must be > 0");
  }
}

OperatingPointPitchGains::Outputs OperatingPointPitchGains::gains(const Inputs& in) const {
  Outputs out;
  const double v = std::max(in.wind_m_s, 0.5);
  const double w = std::max(in.rotor_speed_rad_s, 1e-3);
  const double tsr = w * p_.rotor_radius_m / v;
  const core::SurfaceSample cp = p_.performance->cp_sample(in.pitch_rad, tsr);
  const double k = half_rho_area_ * v * v * v;
  const double dtau_dw = k * (cp.d_dtsr * p_.rotor_radius_m / v / w - cp.value / (w * w));
  const double dtau_dtheta = k * cp.d_dpitch_per_rad / w;
  const double j = p_.drivetrain_inertia_kg_m2;
  out.a_per_s = (dtau_dw + in.demanded_power_w / (p_.generator_efficiency * w * w)) / j;
  out.b_per_s2 = dtau_dtheta / j;
  const double zeta = p_.damping_ratio, wn = p_.natural_frequency_rad_s, n = p_.gearbox_ratio;
  // The weakest pitch sensitivity at which the caps still hold the placed poles; below it the
  // caps bind and the loop is slower than placed (near fine pitch, where pitch barely acts).
  const double b_floor =
      std::max(wn * wn / (n * p_.max_ki),
               (2.0 * zeta * wn + std::max(out.a_per_s, 0.0)) / (n * p_.max_kp_s));
  const double b = std::min(out.b_per_s2, -b_floor);
  out.kp_s = std::clamp((2.0 * zeta * wn + out.a_per_s) / (b * n), -p_.max_kp_s, 0.0);
  out.ki = std::clamp(wn * wn / (b * n), -p_.max_ki, 0.0);
  return out;
}

}  // namespace farm::control
