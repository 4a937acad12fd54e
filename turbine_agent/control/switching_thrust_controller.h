#pragma once
// SwitchingThrustController: the seed paper's mode switch and K(s) (sec. II-B, Fig. 1).
//
//   e        = F_ref - F_hat
//   e_tilde  = e   if e < 0 or e_I < 0,   else 0                 (integral switching law)
//   e_I[k]   = clamp(e_I[k-1] + dt e_tilde[k], e_I,min[k], 0)
//   u[k]     = max(0, -K_P e_tilde[k] - K_I e_I[k])              (u = -K(s) e_tilde)
//   P_dem    = P_ref - u
//
// What the paper leaves open, and the choices made here:
//  * e_I integrates the switched error e_tilde, not e: while the constraint is inactive nothing
//    accumulates, so there is no state to unwind when it activates.
//  * e_I is clamped to <= 0. It only goes negative while the thrust is above the limit, and climbs
//    back at the rate of the (positive) margin once the thrust is below it. When it reaches 0 with
//    e >= 0, e_tilde = 0 and u is exactly 0: P_dem == P_ref bit for bit, the loop is open, and
//    the turbine is back in power tracking. With K_P = 0 (the paper's design), u = -K_I e_I >= 0
//    by construction; for K_P != 0 the max(0, .) keeps u >= 0, so the controller never asks for
//    more than P_ref.
//  * Anti-windup: e_I,min = -(P_ref - P_dem,min) / K_I, so u never exceeds what can be taken off
//    the reference (P_dem >= P_dem,min >= 0) and the integrator cannot wind up past it.
//  * Activation from greedy operation: when the loop closes while P_ref is above the estimated
//    available power, e_I starts at -(P_ref - P_av)/K_I, i.e. P_dem starts at the power the turbine
//    is actually producing. Without this the first (P_ref - P_av) of u would change nothing
//    physical and only delay the thrust reduction.
// Mode: thrust tracking while the loop is closed (e < 0 or e_I < 0), else power tracking.
namespace farm::control {

class SwitchingThrustController {
 public:
  enum class Mode { kPowerTracking = 0, kThrustTracking = 1 };

  struct Parameters {
    double kp_w_per_n = 0;
    double ki_w_per_n_s = 0;
    double min_demanded_power_w = 0;
    double dt_s = 0;
  };
  struct State {
    double error_integral_n_s = 0;  // e_I <= 0
    Mode mode = Mode::kPowerTracking;
    long mode_switches = 0;
  };
  struct Inputs {
    double power_reference_w = 0;
    double thrust_limit_n = 0;
    double thrust_estimate_n = 0;
    double available_power_w = 0;  // estimate, for the activation from greedy operation
  };
  struct Outputs {
    double demanded_power_w = 0;
    double u_w = 0;
    double error_n = 0;
    Mode mode = Mode::kPowerTracking;
  };

  explicit SwitchingThrustController(const Parameters& p);
  Outputs step(const Inputs& in);
  void reset() { state_ = State{}; }
  // Starts with the loop closed and holding u (a trimmed constrained operating point).
  void initialise_holding(double u_w) {
    state_ = State{};
    if (u_w > 0) {
      state_.error_integral_n_s = -u_w / p_.ki_w_per_n_s;
      state_.mode = Mode::kThrustTracking;
    }
  }
  const State& state() const { return state_; }
  const Parameters& parameters() const { return p_; }

 private:
  Parameters p_;
  State state_;
};

}  // namespace farm::control
