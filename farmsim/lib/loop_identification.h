#pragma once
// Identification of the loop the thrust controller closes: the down-regulator (and everything
// under it: pitch and torque loops, actuator, rotor, tower, estimator) driven by P_dem at an
// operating point (wind v, demanded power P0), with the thrust loop open.
//
// Two independent estimates of the frequency responses of F_hat, F_T, the tower-base moment and
// v_hat to P_dem, on the sampled loop (control step dt):
//  * linearised: the response to a step of +d and of -d at k0 (d = 1 % of P0); the central
//    difference (y+ - y-) / (2 d) is the step response of the loop linearised at the trim to
//    O(d^2); its increments are the impulse response g[n] and
//      G(e^{j w dt}) = sum_n g[n] e^{-j w n dt}        (the record ends settled)
//  * chirp: P_dem = P0 + a s(t) sin(phi(t)), a logarithmic sweep from w0 to w1 with cosine
//    tapers, then a quiet tail; G(e^{j w dt}) = sum Y U* / sum |U|^2, the records' DFTs
//    averaged over +/- 10 % in frequency (a smoothed empirical transfer-function estimate).
// Their largest relative difference over the well-excited band [6 w0, w1 / 2] is the cross-check.
// Low-order fits of the linearised step response of F_hat, by output-error least squares:
//   first order        G1(s) = k / (1 + T s)
//   second order + zero G2(s) = k (1 + T_z s) w_n^2 / (s^2 + 2 zeta w_n s + w_n^2)
// with k the record's steady gain; R^2 and the overshoot (peak beyond the final value over
// the final value) of the record and of each fit are reported beside them.
#include <complex>
#include <vector>

#include "core/turbine/turbine_config.h"
#include "turbine_agent/control/controller_config.h"
#include "turbine_agent/control/loop_margins.h"

namespace farm::sim {

struct LoopOperatingPoint {
  double wind_m_s = 0;
  double demanded_power_w = 0;
};

struct LoopIdentificationSetup {
  double dt_s = 0.05;
  double step_duration_s = 150.0;
  double relative_step = 0.01;
  double chirp_relative_amplitude = 0.01;
  double chirp_from_rad_s = 0.005;
  double chirp_to_rad_s = 3.0;
  double chirp_duration_s = 900.0;
  double min_frequency_rad_s = 0.005;
  double max_frequency_rad_s = 10.0;
  int frequency_points = 600;
};

struct StepFit {
  double gain = 0;             // k, per W
  double time_constant_s = 0;  // T (first order)
  double zero_s = 0;           // T_z (second order + zero)
  double natural_frequency_rad_s = 0;
  double damping_ratio = 0;
  double r_squared = 0;
  double overshoot = 0;
};

struct LoopResponse {
  LoopOperatingPoint point;
  double thrust_estimate_n = 0;  // at the trim
  double wind_estimate_m_s = 0;
  std::vector<double> w_rad_s;
  // Linearised responses, per W of P_dem.
  std::vector<std::complex<double>> thrust_estimate, thrust, tower_moment, wind_estimate;
  // The chirp's F_hat response on the same grid, and its largest relative difference from the
  // linearised one over [6 w0, w1 / 2] (the
  // tapers leave the sweep's ends weakly excited).
  std::vector<std::complex<double>> chirp_thrust_estimate;
  double chirp_difference = 0;
  // Step response of F_hat per W, and its fits.
  std::vector<double> step_time_s, step_thrust_estimate;
  double step_overshoot = 0;
  StepFit first_order, second_order;
};

// Throws std::runtime_error naming the point when P0 is not below the available power there.
LoopResponse identify_loop(const core::TurbineConfig& turbine,
                           const control::ControllerConfig& controller,
                           const LoopOperatingPoint& point, const LoopIdentificationSetup& setup,
                           bool with_chirp);

// The operating-point grid: winds from..to step 1 m/s, P_dem from the down-regulation floor to
// 95 % of the available power in `levels` steps.
std::vector<LoopOperatingPoint> loop_operating_grid(const core::TurbineConfig& turbine,
                                                    const control::ControllerConfig& controller,
                                                    double from_wind_m_s, double to_wind_m_s,
                                                    int levels);

// The thrust loop's gains at this point: K_P, K_I as given, the feed-forward's slope c_v and its
// filter from the controller (c_v = 0 without a feed-forward).
control::ThrustLoopGains thrust_loop_gains(const core::TurbineConfig& turbine,
                                           const control::ControllerConfig& controller,
                                           const LoopResponse& r, double kp_w_per_n,
                                           double ki_w_per_n_s, double dt_s);

// Margins of the thrust loop with the controller's gains and feed-forward at this point.
control::SampledLoopMargins thrust_loop_margins(const core::TurbineConfig& turbine,
                                                const control::ControllerConfig& controller,
                                                const LoopResponse& r, double kp_w_per_n,
                                                double ki_w_per_n_s, double dt_s);

// Design of the thrust loop's gain schedule on identified responses. At each wind of the
// responses, over a logarithmic grid of K_P (and K_P = 0) and K_I, the pair whose smallest gain
// crossover over that wind's points is the highest, subject to
//   GM >= gm_min_db + allowance_db,  PM >= pm_min_deg + allowance_deg,  M_s <= max_sensitivity,
//   w_c <= max_crossover_rad_s (0: the natural frequency the pitch loop is placed at while
//   down-regulated: the thrust loop is no faster than the speed loop it drives)
// at every point, the margins computed on the sampled responses (loop_margins.h, with the
// feed-forward). A point whose |L| stays below 1 over the whole band (an integral crossover
// below it) counts with w_min |L(w_min)|, the crossover of the integrator it then is. Where the
// feed-forward alone (K_P = K_I = 0) already has M_s above the ceiling, the ceiling there is that
// M_s: the PI may raise it by at most 5 %. The
// allowance covers the interpolation of the schedule between winds and the estimator's offset
// from the true wind. Throws std::runtime_error naming the wind when no pair of the grid holds.
struct ThrustGainDesignTargets {
  double gm_min_db = 6.0;
  double pm_min_deg = 45.0;
  double allowance_db = 3.0;
  double allowance_deg = 5.0;
  double max_sensitivity = 1.7;  // M_s ceiling: keeps the crossover where the loop is robust
  double max_crossover_rad_s = 0;
  double kp_from_w_per_n = 1e-3, kp_to_w_per_n = 30.0;
  double ki_from_w_per_n_s = 1e-4, ki_to_w_per_n_s = 10.0;
  int grid_points = 41;  // per decade range of each gain, log-spaced (plus K_P = 0)
};
struct ThrustGainDesignPoint {
  double wind_m_s = 0;
  double kp_w_per_n = 0;
  double ki_w_per_n_s = 0;
  // Smallest GM, PM, crossover (with the estimate above); largest M_s over the points.
  control::SampledLoopMargins worst;
  std::size_t points = 0;
};
std::vector<ThrustGainDesignPoint> design_thrust_schedule(
    const core::TurbineConfig& turbine, const control::ControllerConfig& controller,
    const std::vector<LoopResponse>& responses, double dt_s, const ThrustGainDesignTargets& t);

}  // namespace farm::sim
