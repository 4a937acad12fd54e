#include "turbine_agent/control/gain_scheduled_pi.h"

#include <algorithm>
#include <stdexcept>

namespace farm::control {

GainScheduledPi::GainScheduledPi(Parameters p) : p_(std::move(p)) {
  const auto n = p_.schedule_pitch_rad.size();
  if (n == 0 || p_.kp_s.size() != n || p_.ki.size() != n) {
    throw std::invalid_argument("GainScheduledPi: schedule, KP and KI need the same length > 0");
  }
  for (std::size_t i = 1; i < n; ++i) {
    if (!(p_.schedule_pitch_rad[i] > p_.schedule_pitch_rad[i - 1])) {
      throw std::invalid_argument("GainScheduledPi: schedule pitch must be strictly ascending");
    }
  }
  if (!(p_.max_output_rad > p_.min_output_rad) || !(p_.dt_s > 0)) {
    throw std::invalid_argument("GainScheduledPi: need max > min output and dt > 0");
  }
}

double GainScheduledPi::interpolate(const std::vector<double>& y, double x) const {
  const auto& xs = p_.schedule_pitch_rad;
  if (x <= xs.front()) return y.front();
  if (x >= xs.back()) return y.back();
  const auto it = std::upper_bound(xs.begin(), xs.end(), x);
  const std::size_t i = static_cast<std::size_t>(it - xs.begin());
  const double w = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
  return y[i - 1] + w * (y[i] - y[i - 1]);
}

double GainScheduledPi::step(double e, double schedule_pitch_rad) {
  return step_with_gains(e, kp(schedule_pitch_rad), ki(schedule_pitch_rad));
}

double GainScheduledPi::step_with_gains(double e, double kp_now, double ki_now) {
  state_.integrator_rad = std::clamp(state_.integrator_rad + p_.dt_s * ki_now * e,
                                     p_.min_output_rad, p_.max_output_rad);
  return std::clamp(kp_now * e + state_.integrator_rad, p_.min_output_rad, p_.max_output_rad);
}

}  // namespace farm::control
