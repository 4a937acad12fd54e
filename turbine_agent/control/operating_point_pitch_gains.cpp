#include "turbine_agent/control/operating_point_pitch_gains.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

namespace farm::control {

double OperatingPointPitchGains::placed_phase_margin_deg(const Parameters& p, double zeta,
                                                         double wn) {
  using C = std::complex<double>;
  const auto second_order = [](C s, double w, double z) {
    return w > 0 ? w * w / (s * s + 2.0 * z * w * s + w * w) : C(1.0);
  };
  const auto loop = [&](double w) {
    const C s(0.0, w);
    return (2.0 * zeta * wn * s + wn * wn) / (s * s) *
           second_order(s, p.speed_filter_corner_rad_s, p.speed_filter_damping_ratio) *
           second_order(s, p.actuator_natural_frequency_rad_s, p.actuator_damping_ratio) *
           std::exp(-s * (0.5 * p.step_s));
  };
  // |L| falls monotonically here (a PI on a double integrator under low-pass lags): the first
  // crossing of 1 on a logarithmic sweep, refined by bisection.
  constexpr int kPoints = 2000;
  const double lo = std::log(1e-4), hi = std::log(1e3);
  double w_prev = std::exp(lo);
  for (int i = 1; i <= kPoints; ++i) {
    const double w = std::exp(lo + (hi - lo) * i / kPoints);
    if (std::abs(loop(w_prev)) >= 1.0 && std::abs(loop(w)) < 1.0) {
      double a = w_prev, b = w;
      for (int k = 0; k < 60; ++k) {
        const double m = std::sqrt(a * b);
        (std::abs(loop(m)) >= 1.0 ? a : b) = m;
      }
      double pm = 180.0 + std::arg(loop(std::sqrt(a * b))) * 180.0 / std::numbers::pi;
      if (pm > 180.0) pm -= 360.0;
      return pm;
    }
    w_prev = w;
  }
  return 180.0;
}

double OperatingPointPitchGains::placed_natural_frequency_rad_s(const Parameters& p) {
  const double zeta = p.damping_ratio, wn = p.natural_frequency_rad_s;
  const double need = p.min_phase_margin_deg;
  if (need <= 0 || placed_phase_margin_deg(p, zeta, wn) >= need) return wn;
  double ok = 0.01 * wn, bad = wn;
  if (placed_phase_margin_deg(p, zeta, ok) < need) {
    throw std::invalid_argument(
        "OperatingPointPitchGains: no natural frequency down to 1 % of w_n keeps the phase margin "
        "with the speed filter and the actuator");
  }
  while (bad - ok > 1e-4 * wn) {
    const double m = 0.5 * (ok + bad);
    (placed_phase_margin_deg(p, zeta, m) >= need ? ok : bad) = m;
  }
  return ok;
}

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
  if (!(p_.speed_filter_corner_rad_s >= 0) || !(p_.actuator_natural_frequency_rad_s >= 0) ||
      !(p_.step_s >= 0) || !(p_.speed_filter_damping_ratio >= 0) ||
      !(p_.actuator_damping_ratio >= 0)) {
    throw std::invalid_argument(
        "OperatingPointPitchGains: filter and actuator frequencies and the step must be >= 0, "
        "their damping ratios >= 0");
  }
  if (!(p_.min_phase_margin_deg >= 0 && p_.min_phase_margin_deg < 90)) {
    throw std::invalid_argument(
        "OperatingPointPitchGains: min_phase_margin_deg must be in [0, 90)");
  }
  wn_rad_s_ = placed_natural_frequency_rad_s(p_);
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
  const double zeta = p_.damping_ratio, wn = wn_rad_s_, n = p_.gearbox_ratio;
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
