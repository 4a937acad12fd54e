#include "turbine_agent/control/switching_thrust_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace farm::control {

namespace {
constexpr double kReleaseRatePerS = 0.01;
}  // namespace

SwitchingThrustController::SwitchingThrustController(const Parameters& p)
    : p_(p),
      feedforward_alpha_(p.feedforward_corner_frequency_rad_s > 0
                             ? 1.0 - std::exp(-p.feedforward_corner_frequency_rad_s * p.dt_s)
                             : 1.0) {
  if (!(p_.ki_w_per_n_s > 0)) throw std::invalid_argument("SwitchingThrustController: K_I <= 0");
  if (!(p_.kp_w_per_n >= 0)) throw std::invalid_argument("SwitchingThrustController: K_P < 0");
  if (!(p_.dt_s > 0)) throw std::invalid_argument("SwitchingThrustController: dt <= 0");
  if (!(p_.min_demanded_power_w >= 0)) {
    throw std::invalid_argument("SwitchingThrustController: minimum demanded power < 0");
  }
  if (!(p_.thrust_margin >= 0 && p_.thrust_margin < 0.5)) {
    throw std::invalid_argument("SwitchingThrustController: thrust margin outside [0, 0.5)");
  }
}

SwitchingThrustController::Outputs SwitchingThrustController::step(const Inputs& in) {
  Outputs out;
  out.thrust_target_n = thrust_target_n(in.thrust_limit_n);
  out.error_n = out.thrust_target_n - in.thrust_estimate_n;
  const double u_max = std::max(in.power_reference_w - p_.min_demanded_power_w, 0.0);
  double u_ff = 0.0;
  const double p_c = in.available_power_w > 0 ? std::min(in.power_reference_w, in.available_power_w)
                                              : in.power_reference_w;
  const double target = std::min(in.feedforward_power_w, p_c);
  if (!state_.feedforward_active && target < p_c) {
    state_.feedforward_active = true;
    state_.feedforward_power_w = p_c;
  }
  if (state_.feedforward_active) {
    double step = feedforward_alpha_ * (target - state_.feedforward_power_w);
    if (target >= p_c) {
      // Released: climb at least 1 % of P_c a second, so the release ends in finite time.
      step = std::min(std::max(step, kReleaseRatePerS * p_c * p_.dt_s),
                      p_c - state_.feedforward_power_w);
    }
    state_.feedforward_power_w += step;
    if (target >= p_c && state_.feedforward_power_w >= p_c) state_.feedforward_active = false;
    u_ff = std::clamp(in.power_reference_w - state_.feedforward_power_w, 0.0, u_max);
  }
  out.feedforward_u_w = u_ff;
  const double kp = in.kp_w_per_n >= 0 ? in.kp_w_per_n : p_.kp_w_per_n;
  const double ki = in.ki_w_per_n_s >= 0 ? in.ki_w_per_n_s : p_.ki_w_per_n_s;
  double u_i = state_.integral_w;
  if (std::isnan(out.error_n)) {
    // No usable thrust estimate this step: hold the integral (and so u) where it is.
    out.u_w = std::clamp(u_ff + u_i, 0.0, u_max);
    out.demanded_power_w = in.power_reference_w - out.u_w;
    out.mode = state_.mode;
    return out;
  }
  const double e = out.error_n;
  const bool closed = e < 0.0 || u_i > 0.0 || u_ff > 0.0;
  const double e_tilde = closed ? e : 0.0;
  if (closed) {
    if (u_i == 0.0 && u_ff == 0.0 && in.power_reference_w > in.available_power_w &&
        in.available_power_w > 0) {
      u_i = in.power_reference_w - in.available_power_w;
    }
    // e_tilde is +inf only when the limit is +inf with the loop still closed: the integral goes
    // to its lower bound at once, as an infinite error would take it.
    u_i = std::isfinite(e_tilde) ? u_i - ki * p_.dt_s * e_tilde : -u_ff;
    u_i = std::clamp(u_i, -u_ff, u_max - u_ff);
  } else {
    u_i = 0.0;
  }
  const double p_term = std::isfinite(e_tilde) ? -kp * e_tilde : 0.0;
  const double u = closed ? std::clamp(u_ff + u_i + p_term, 0.0, u_max) : 0.0;
  out.u_w = u;
  out.demanded_power_w = in.power_reference_w - u;
  out.mode = closed ? Mode::kThrustTracking : Mode::kPowerTracking;
  if (out.mode != state_.mode) ++state_.mode_switches;
  state_.mode = out.mode;
  state_.integral_w = u_i;
  return out;
}

}  // namespace farm::control
