#include "turbine_agent/control/thrust_loop_design.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace farm::control {

ThrustLoopDesign design_thrust_loop(const FirstOrderModel& g, double zeta) {
  if (!(g.a_n_per_w_s > 0)) throw std::invalid_argument("thrust loop design: A must be > 0");
  if (!(g.b_per_s > 0)) throw std::invalid_argument("thrust loop design: B must be > 0");
  if (!(zeta > 0)) throw std::invalid_argument("thrust loop design: zeta must be > 0");
  ThrustLoopDesign d;
  d.damping_ratio = zeta;
  d.natural_frequency_rad_s = g.b_per_s / (2.0 * zeta);
  d.kp_w_per_n = 0.0;
  d.ki_w_per_n_s = d.natural_frequency_rad_s * d.natural_frequency_rad_s / g.a_n_per_w_s;
  return d;
}

LoopMargins loop_margins(const FirstOrderModel& g, const ThrustLoopDesign& k) {
  const double a = g.a_n_per_w_s, b = g.b_per_s;
  const double p = b * b - k.kp_w_per_n * k.kp_w_per_n * a * a;
  const double q = k.ki_w_per_n_s * k.ki_w_per_n_s * a * a;
  const double w2 = 0.5 * (-p + std::sqrt(p * p + 4.0 * q));
  LoopMargins m;
  m.crossover_rad_s = std::sqrt(w2);
  const double rad_to_deg = 180.0 / std::numbers::pi;
  m.phase_margin_deg = 180.0 +
                       rad_to_deg * std::atan2(k.kp_w_per_n * m.crossover_rad_s, k.ki_w_per_n_s) -
                       90.0 - rad_to_deg * std::atan(m.crossover_rad_s / b);
  return m;
}

}  // namespace farm::control
