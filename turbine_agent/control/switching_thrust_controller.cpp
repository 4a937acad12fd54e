#include "turbine_agent/control/switching_thrust_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace farm::control {

SwitchingThrustController::SwitchingThrustController(const Parameters& p) : p_(p) {
  if (!(p_.ki_w_per_n_s > 0)) throw std::invalid_argument("SwitchingThrustController: K_I <= 0");
  if (!(p_.dt_s > 0)) throw std::invalid_argument("SwitchingThrustController: dt <= 0");
  if (!(p_.min_demanded_power_w >= 0)) {
    throw std::invalid_argument("SwitchingThrustController: minimum demanded power < 0");
  }
}

SwitchingThrustController::Outputs SwitchingThrustController::step(const Inputs& in) {
  Outputs out;
  out.error_n = in.thrust_limit_n - in.thrust_estimate_n;
  if (std::isnan(out.error_n)) {
    // No usable thrust estimate this step: hold the integral (and so u) where it is.
    const double u_held = -p_.ki_w_per_n_s * state_.error_integral_n_s;
    out.u_w = std::max(0.0, u_held);
    out.demanded_power_w = in.power_reference_w - out.u_w;
    out.mode = state_.mode;
    return out;
  }
  const double e = out.error_n;
  double e_i = state_.error_integral_n_s;
  const bool closed = e < 0.0 || e_i < 0.0;
  const double e_tilde = closed ? e : 0.0;
  const double e_i_min =
      -std::max(in.power_reference_w - p_.min_demanded_power_w, 0.0) / p_.ki_w_per_n_s;

  if (closed) {
    if (e_i == 0.0 && in.power_reference_w > in.available_power_w && in.available_power_w > 0) {
      e_i = -(in.power_reference_w - in.available_power_w) / p_.ki_w_per_n_s;
    }
    e_i = std::clamp(e_i + p_.dt_s * e_tilde, e_i_min, 0.0);
  }
  // e_tilde is infinite only when the limit is +inf with the loop still closed; the P term then
  // has nothing meaningful to add.
  const double p_term = std::isfinite(e_tilde) ? -p_.kp_w_per_n * e_tilde : 0.0;
  const double u = std::max(0.0, p_term - p_.ki_w_per_n_s * e_i);
  out.u_w = u;
  out.demanded_power_w = in.power_reference_w - u;
  out.mode = closed ? Mode::kThrustTracking : Mode::kPowerTracking;
  if (out.mode != state_.mode) ++state_.mode_switches;
  state_.mode = out.mode;
  state_.error_integral_n_s = e_i;
  return out;
}

}  // namespace farm::control
