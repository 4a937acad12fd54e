#pragma once
// TurbineController: the seed paper's Fig. 1 in one block (one `step` per control period).
//
//   v_hat  = I&I(omega_r, tau_g, theta)                       wind-speed estimator [liu2022]
//   F_hat  = c 1/2 rho pi R^2 v_hat^2 Ct(R omega_r / v_hat, theta)     eq. (thrusteq)
//   P_av   = min(P_rated, eta 1/2 rho pi R^2 v_hat^3 Cp_max(theta_fine))  available power
//   P_ff   = P_ss^-1((1 - m) F_ref, v_hat)                   feed-forward (steady_thrust_map.h)
//   P_dem  = P_ref - u,  u = u_ff - K(s) e_tilde              switching thrust controller
//   (theta_c, tau_c) = D(P_dem, omega_g)                       APC-pitch down-regulator, which
//                                                             is the baseline when P_dem >= P_av
// K(s): with `model: identified` the PI gains come from the schedule over the estimated wind that
// `farmsim identify --write` designs on the identified loop, with the feed-forward; with
// `model: paper`, the paper's K_P = 0, K_I = w_n^2 / A from its first-order G(s) and no
// feed-forward (thrust_loop_design.h). A non-finite measurement channel is replaced by its last
// valid value (counted in rejected_measurements) before any block sees it. References are checked
// every step: a non-finite or negative P_ref, or a non-finite or non-positive F_ref (+infinity
// means "no limit"), is rejected, counted, recorded as an event for the caller to log, and the last
// valid value is used.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "turbine_agent/control/controller_config.h"
#include "turbine_agent/control/ii_wind_speed_estimator.h"
#include "turbine_agent/control/power_down_regulator.h"
#include "turbine_agent/control/steady_thrust_map.h"
#include "turbine_agent/control/switching_thrust_controller.h"
#include "turbine_agent/control/thrust_estimator.h"

namespace farm::control {

struct TurbineMeasurement {
  double rotor_speed_rad_s = 0;
  double generator_speed_rad_s = 0;
  double generator_torque_n_m = 0;
  double pitch_rad = 0;
  double electrical_power_w = 0;
};

struct TurbineReferences {
  double power_w = 0;         // P_ref
  double thrust_limit_n = 0;  // F_ref
};

struct TurbineControllerOutputs {
  double pitch_command_rad = 0;
  double torque_command_n_m = 0;
  // Status (what the agent publishes)
  double power_reference_w = 0;  // the P_ref in use (after validation)
  double thrust_limit_n = 0;     // the F_ref in use
  double demanded_power_w = 0;
  double u_w = 0;
  double feedforward_u_w = 0;
  double thrust_estimate_n = 0;
  double wind_estimate_m_s = 0;
  double available_power_w = 0;
  SwitchingThrustController::Mode mode = SwitchingThrustController::Mode::kPowerTracking;
  bool greedy = true;
  double region = 0;
};

struct ControllerEvent {
  long step = 0;
  std::string what;
  double value = 0;
};

class TurbineController {
 public:
  TurbineController(const ControllerConfig& config, const core::TurbineConfig& turbine,
                    double dt_s);

  // Starts at a steady operating point: the estimator at the wind, the thrust loop holding u
  // (0: open), the down-regulator at the measured speed, pitch and torque.
  void initialise(const TurbineMeasurement& m, double wind_m_s, double u_w = 0.0);
  TurbineControllerOutputs step(const TurbineMeasurement& m, const TurbineReferences& r);

  // Events recorded since the last call (rejected references); the caller logs them.
  std::vector<ControllerEvent> take_events();
  long rejected_references() const { return rejected_references_; }
  long mode_switches() const { return thrust_controller_.state().mode_switches; }
  long rejected_measurements() const { return rejected_measurements_; }

  const ThrustLoopDesign& design() const { return design_; }
  const PowerDownRegulator& regulator() const { return regulator_; }
  const IiWindSpeedEstimator& estimator() const { return estimator_; }
  const SteadyThrustMap* thrust_map() const { return thrust_map_ ? &*thrust_map_ : nullptr; }
  const SwitchingThrustController& thrust_controller() const { return thrust_controller_; }
  // The scheduled thrust-loop gains at a wind estimate (K_P in W/N, K_I in W/(N s)).
  std::pair<double, double> thrust_gains(double wind_m_s) const;
  // The feed-forward power at a wind for a limit (+infinity: none, or the limit cannot bind).
  double feedforward_power_w(double thrust_limit_n, double wind_m_s) const;
  double available_power_w(double wind_m_s) const;
  double minimum_demanded_power_w() const { return config_.thrust.min_demanded_power_w; }
  double thrust_calibration() const { return config_.thrust.calibration; }

 private:
  void reject(const std::string& what, double value);

  ControllerConfig config_;
  double half_rho_area_eta_cp_;
  double rated_power_w_;
  ThrustLoopDesign design_;
  IiWindSpeedEstimator estimator_;
  ThrustEstimator thrust_estimator_;
  SwitchingThrustController thrust_controller_;
  PowerDownRegulator regulator_;
  std::optional<SteadyThrustMap> thrust_map_;
  TurbineMeasurement last_valid_measurement_;
  long rejected_measurements_ = 0;
  TurbineReferences last_valid_;
  bool have_valid_ = false;
  long step_ = 0;
  double pending_hold_u_w_ = 0;  // u of a trimmed start, split with the feed-forward at step 1
  long rejected_references_ = 0;
  std::vector<ControllerEvent> events_;
};

}  // namespace farm::control
