#pragma once
// SwitchingThrustController: the seed paper's integral switching law (sec. II-B, Fig. 1) with a
// feed-forward of the demanded power that holds the thrust target at the estimated wind, and a
// PI whose gains the caller schedules on the operating point.
//
//   F_t      = (1 - m) F_ref                                     (m: thrust margin)
//   P_c      = min(P_ref, P_av)                                  (what it makes without a limit)
//   P_f      = LPF_wf(min(P_ss^-1(F_t, v_hat), P_c)), from P_c when it starts to bind, and
//              back to P_c at no less than 1 % of P_c a second once it does not
//   u_ff     = max(0, P_ref - P_f)                                (feed-forward; 0 if none)
//   e        = F_t - F_hat
//   closed   = e < 0  or  u_I > 0  or  u_ff > 0
//   e_tilde  = e if closed, else 0                               (integral switching law)
//   u_I[k]   = clamp(u_I[k-1] - K_I[k] dt e_tilde[k],  -u_ff,  u_max - u_ff)
//   u[k]     = clamp(u_ff + u_I[k] - K_P[k] e_tilde[k],  0,  u_max),   u_max = P_ref - P_dem,min
//   P_dem    = P_ref - u
// With no feed-forward (u_ff = 0) this is the paper's law: u_I = -K_I e_I integrates the switched
// error, is clamped at 0 from below, and the loop opens when it is back at 0 with e >= 0.
// What the paper leaves open, and the choices made here:
//  * The integral is kept in power units (u_I, W), so the gains may change every step without a
//    bump in u (a scheduled K_I scales the increments, not the stored integral).
//  * While open, u_I = 0 and u = 0 exactly: P_dem == P_ref bit for bit, the turbine tracks power.
//  * u >= 0 always: the controller never asks for more than P_ref.
//  * Anti-windup: u_I is clamped so that u stays in [0, u_max]; at a bound it stops integrating.
//  * The feed-forward is the steady inverse of the thrust under the down-regulator at the
//    estimated wind (steady_thrust_map.h): a limit that switches on, a wind that rises or a P_ref
//    step take the demanded power straight to where the thrust target holds, the PI only
//    corrects the model's error. As the wind estimate rises towards where the limit would bind,
//    u_ff rises before the thrust gets there: the limit is anticipated, not waited for. Its
//    first-order filter matches the down-regulator's speed-reference filter: the thrust
//    response of the down-regulator to a P_dem step undershoots its new value by about its own
//    size (the torque follows P_dem at once, the speed reference with that lag), and a step of
//    the feed-forward itself would throw the thrust well past the target.
//  * Activation from greedy operation without a feed-forward: when the loop closes with P_ref above
//    the estimated available power, u_I starts at P_ref - P_av, the power the turbine actually
//    makes; otherwise the first (P_ref - P_av) of u would change nothing physical.
// Mode: thrust tracking while the loop is closed, else power tracking. Units: W, N, s.
#include <algorithm>
#include <cmath>
#include <limits>

namespace farm::control {

class SwitchingThrustController {
 public:
  enum class Mode { kPowerTracking = 0, kThrustTracking = 1 };

  struct Parameters {
    double kp_w_per_n = 0;    // default K_P when the caller schedules none
    double ki_w_per_n_s = 0;  // default K_I when the caller schedules none
    double min_demanded_power_w = 0;
    double dt_s = 0;
    double thrust_margin = 0;  // m, fraction of F_ref tracked below it, [0, 0.5)
    double feedforward_corner_frequency_rad_s = 0;  // w_f of the feed-forward's filter (0: none)
  };
  struct State {
    double integral_w = 0;           // u_I
    double feedforward_power_w = 0;  // P_ff after its filter, while the feed-forward acts
    bool feedforward_active = false;
    Mode mode = Mode::kPowerTracking;
    long mode_switches = 0;
  };
  static constexpr double kNoFeedforward = std::numeric_limits<double>::infinity();
  struct Inputs {
    double power_reference_w = 0;
    double thrust_limit_n = 0;
    double thrust_estimate_n = 0;
    double available_power_w = 0;  // estimate, for the activation from greedy operation
    // P_ff for the thrust target at the wind estimate; +infinity: no feed-forward.
    double feedforward_power_w = kNoFeedforward;
    double kp_w_per_n = -1;  // scheduled gains this step; negative: the parameters'
    double ki_w_per_n_s = -1;
  };
  struct Outputs {
    double demanded_power_w = 0;
    double u_w = 0;
    double feedforward_u_w = 0;
    double error_n = 0;  // F_t - F_hat
    double thrust_target_n = 0;
    Mode mode = Mode::kPowerTracking;
  };

  explicit SwitchingThrustController(const Parameters& p);
  Outputs step(const Inputs& in);
  void reset() { state_ = State{}; }
  // Starts with the loop closed and holding u (a trimmed constrained operating point) at the
  // power reference P_ref, the feed-forward already at P_ff (+infinity: none).
  void initialise_holding(double u_w, double power_reference_w = 0.0,
                          double feedforward_power_w = kNoFeedforward) {
    state_ = State{};
    const double u_ff = std::isfinite(feedforward_power_w)
                            ? std::max(power_reference_w - feedforward_power_w, 0.0)
                            : 0.0;
    if (u_w > 0 || u_ff > 0) {
      state_.integral_w = u_w - u_ff;
      state_.mode = Mode::kThrustTracking;
    }
    if (u_ff > 0) {
      state_.feedforward_active = true;
      state_.feedforward_power_w = feedforward_power_w;
    }
  }
  double thrust_target_n(double thrust_limit_n) const {
    return (1.0 - p_.thrust_margin) * thrust_limit_n;
  }
  const State& state() const { return state_; }
  const Parameters& parameters() const { return p_; }

 private:
  Parameters p_;
  double feedforward_alpha_;  // 1 - exp(-w_f dt): the feed-forward filter's step
  State state_;
};

}  // namespace farm::control
