#include "turbine_agent/control/torque_law.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace farm::control {

TorqueLaw::TorqueLaw(const Parameters& p) : p_(p) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("TorqueLaw: ") + what);
  };
  require(p.region2_gain_n_m_s2 > 0, "region2_gain must be > 0");
  require(p.cut_in_generator_speed_rad_s >= 0, "cut-in speed must be >= 0");
  require(p.region2_generator_speed_rad_s > p.cut_in_generator_speed_rad_s,
          "region-2 start speed must be above the cut-in speed");
  require(p.rated_generator_speed_rad_s > p.region2_generator_speed_rad_s,
          "rated speed must be above the region-2 start speed");
  require(p.rated_speed_fraction > 0 && p.rated_speed_fraction <= 1, "rated fraction in (0, 1]");
  require(p.slip > 0 && p.slip < 1, "slip must be in (0, 1)");
  require(p.rated_power_w > 0 && p.generator_efficiency > 0 && p.max_torque_n_m > 0,
          "rated power, efficiency and max torque must be > 0");

  omega_rt_ = p.rated_speed_fraction * p.rated_generator_speed_rad_s;
  omega_sync_ = omega_rt_ / (1.0 + p.slip);
  const double k = p.region2_gain_n_m_s2;
  const double w2 = p.region2_generator_speed_rad_s;
  slope15_ = k * w2 * w2 / (w2 - p.cut_in_generator_speed_rad_s);
  slope25_ = (p.rated_power_w / (p.generator_efficiency * omega_rt_)) / (omega_rt_ - omega_sync_);
  // K omega^2 = s25 (omega - omega_sync): the lower root is where region 2 hands over.
  const double disc = slope25_ * (slope25_ - 4.0 * k * omega_sync_);
  require(disc >= 0,
          "K omega^2 never meets the region-2.5 line: the region-2 gain is too high for the slip");
  omega_tr_ = (slope25_ - std::sqrt(disc)) / (2.0 * k);
  require(omega_tr_ > w2, "region 2.5 starts below region 2: the region-2 gain is too high");
  require(omega_tr_ < omega_rt_,
          "K omega^2 reaches rated torque before rated speed: the region-2 gain is too high");
}

double TorqueLaw::below_rated(double w) const {
  double tau;
  if (w <= p_.cut_in_generator_speed_rad_s) {
    tau = 0.0;
  } else if (w < p_.region2_generator_speed_rad_s) {
    tau = slope15_ * (w - p_.cut_in_generator_speed_rad_s);
  } else if (w < omega_tr_) {
    tau = p_.region2_gain_n_m_s2 * w * w;
  } else if (w < omega_rt_) {
    tau = slope25_ * (w - omega_sync_);
  } else {
    tau = constant_power(w);
  }
  return std::min(tau, p_.max_torque_n_m);
}

double TorqueLaw::constant_power(double w) const {
  // The speed floor keeps the torque finite when the generator is nearly stopped.
  const double w_safe = std::max(w, p_.cut_in_generator_speed_rad_s + 1e-3);
  return std::min(p_.rated_power_w / (p_.generator_efficiency * w_safe), p_.max_torque_n_m);
}

double TorqueLaw::region(double w, bool pitching) const {
  if (pitching || w >= omega_rt_) return 3.0;
  if (w <= p_.cut_in_generator_speed_rad_s) return 1.0;
  if (w < p_.region2_generator_speed_rad_s) return 1.5;
  if (w < omega_tr_) return 2.0;
  return 2.5;
}

}  // namespace farm::control
