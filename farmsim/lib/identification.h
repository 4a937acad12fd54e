#pragma once
// Identification of G(s) = F_T(s) / P_dem(s) = A / (s + B) on our plant (seed paper sec. III):
// the turbine runs the APC-pitch down-regulator alone (no thrust loop) in a uniform wind, starts
// trimmed at P_from, and takes a step of the demanded power to P_to. A and B minimise the squared
// error between the simulated thrust and the model's step response (output-error least squares)
//   y(t) = F_T(t) - F_T(t0) ~ (A / B) dP (1 - exp(-B (t - t0))),  t >= t0:
// for a given B the best A is linear least squares; B is found by a scan of log B refined by a
// golden-section search. The output-error fit is used rather than a one-step-ahead (ARX) fit
// because the APC-pitch thrust response overshoots (the pitch first drops to let the rotor
// accelerate to its new speed reference): an ARX fit then trades the DC gain for the overshoot,
// while the output-error fit keeps the DC gain of the steady states, which is what the thrust
// loop's integral action works against.
#include <vector>

#include "core/turbine/turbine_config.h"
#include "turbine_agent/control/controller_config.h"
#include "turbine_agent/control/thrust_loop_design.h"

namespace farm::sim {

struct IdentificationSetup {
  double wind_m_s = 9.0;
  double power_from_w = 3.0e6;
  double power_to_w = 4.0e6;
  double step_time_s = 10.0;
  double duration_s = 90.0;
  double dt_s = 0.05;
  // Fit the estimated thrust F_hat (the signal the thrust loop feeds back) instead of the true one.
  bool use_estimated_thrust = false;
};

struct IdentificationResult {
  control::FirstOrderModel model;
  double r_squared = 0;  // of the step-response fit
  double initial_thrust_n = 0;
  double final_thrust_n = 0;
  std::vector<double> time_s, thrust_n, demanded_power_w,
      model_thrust_n;  // thrust_n: the fitted one
  std::vector<double> true_thrust_n, estimated_thrust_n;
};

IdentificationResult identify_thrust_model(const core::TurbineConfig& turbine,
                                           const control::ControllerConfig& controller,
                                           const IdentificationSetup& setup);

}  // namespace farm::sim
