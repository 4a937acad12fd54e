#pragma once
// Design of the thrust-tracking PI K(s) = K_P + K_I/s on the identified model G(s) = A/(s + B)
// (seed paper, sec. II-B). Closed loop: s^2 + (B + K_P A) s + K_I A = s^2 + 2 zeta w_n s + w_n^2.
// With K_P = 0 (the paper's choice): w_n = B / (2 zeta), K_I = w_n^2 / A.
// Units (docs/thrust_control.md, "Units"): thrust in N and power in W, so A is in N/(W s), B in 1/s
// and K_I in W/(N s).
//
// Loop analysis of L(s) = K(s) G(s): |L(j w_c)| = 1 solves
//   w^4 + (B^2 - K_P^2 A^2) w^2 - K_I^2 A^2 = 0,
// and the phase margin is 180 deg + atan2(K_P w_c, K_I) - 90 deg - atan(w_c / B).
namespace farm::control {

struct FirstOrderModel {
  double a_n_per_w_s = 0;  // A
  double b_per_s = 0;      // B
};

struct ThrustLoopDesign {
  double kp_w_per_n = 0;
  double ki_w_per_n_s = 0;
  double natural_frequency_rad_s = 0;
  double damping_ratio = 0;
};

struct LoopMargins {
  double crossover_rad_s = 0;
  double phase_margin_deg = 0;
};

// Throws std::invalid_argument for A <= 0, B <= 0 or zeta <= 0.
ThrustLoopDesign design_thrust_loop(const FirstOrderModel& g, double damping_ratio);
LoopMargins loop_margins(const FirstOrderModel& g, const ThrustLoopDesign& k);

}  // namespace farm::control
