#pragma once
// BaselineController: the turbine's own ROSCO-like controller (a discrete block, fixed dt).
//
//   omega_f   = LPF2(omega_g)                                   (ROSCO F_LPF, 2nd order)
//   pitching  = theta_{k-1} >= theta_fine + theta_switch        (Jonkman VS_Rgn3MP)
//   tau_c     = ratelim(TorqueLaw(omega_f, pitching), tau_{k-1}, tau_rate_max dt)
//   theta_c   = ratelim(PI_GS(omega_ref - omega_f; theta_{k-1}), theta_{k-1}, theta_rate_max dt)
// As in ROSCO, the pitch loop schedules its gains on, and measures, its own last command; the
// plant's pitch sensor is not needed. Limits: theta in [theta_fine, theta_max], tau in
// [0, tau_max]. A non-finite speed measurement is rejected (counted) and the last valid one used.
#include "turbine_agent/control/controller_config.h"
#include "turbine_agent/control/gain_scheduled_pi.h"
#include "turbine_agent/control/low_pass_filter.h"
#include "turbine_agent/control/torque_law.h"

namespace farm::control {

struct BaselineInputs {
  double generator_speed_rad_s = 0;
};

struct BaselineOutputs {
  double pitch_command_rad = 0;
  double torque_command_n_m = 0;
  double filtered_generator_speed_rad_s = 0;
  double region = 0;  // 1, 1.5, 2, 2.5, 3
};

class BaselineController {
 public:
  struct State {
    double last_pitch_rad = 0;
    double last_torque_n_m = 0;
    double last_valid_speed_rad_s = 0;
    long rejected_inputs = 0;
  };

  BaselineController(const ControllerConfig& config, const core::TurbineConfig& turbine,
                     double dt_s);

  // Puts every internal state at the steady operating point (speed, pitch, torque), so that a
  // run starting from a trimmed plant starts without a transient.
  void initialise(double generator_speed_rad_s, double pitch_rad, double torque_n_m);
  BaselineOutputs step(const BaselineInputs& in);

  const TorqueLaw& torque_law() const { return torque_law_; }
  const ControllerConfig& config() const { return config_; }
  const State& state() const { return state_; }
  double dt_s() const { return dt_s_; }

 private:
  ControllerConfig config_;
  double dt_s_;
  double max_torque_n_m_;
  double max_torque_step_n_m_;
  TorqueLaw torque_law_;
  SecondOrderLowPass speed_filter_;
  GainScheduledPi pitch_pi_;
  State state_;
};

// The torque law of a controller config on a turbine (shared by the baseline and APC blocks).
TorqueLaw make_torque_law(const ControllerConfig& config, const core::TurbineConfig& turbine);

}  // namespace farm::control
