#pragma once
// BaselineController: the turbine's own ROSCO-like controller (a discrete block, fixed dt).
//
//   omega_f   = LPF2(omega_g)                                   (ROSCO F_LPF, 2nd order)
//   pitching  = theta_{k-1} >= theta_fine + theta_switch        (Jonkman VS_Rgn3MP)
//   tau_c     = ratelim(TorqueLaw(omega_f, pitching), tau_{k-1}, tau_rate_max dt)
//   theta_c   = ratelim(PI_GS(omega_rated - omega_f; theta_{k-1}), theta_{k-1}, theta_rate_max dt)
// As in ROSCO, the pitch loop schedules its gains on, and measures, its own last command; the
// plant's pitch sensor is not needed. Limits: theta in [theta_fine, theta_max], tau in
// [0, tau_max]. A non-finite speed measurement is rejected (counted) and the last valid one used.
//
// It is the greedy mode of the PowerDownRegulator (which switches to it whenever the demanded
// power is not below what the wind offers), so the two can never drift apart.
#include <limits>

#include "turbine_agent/control/power_down_regulator.h"

namespace farm::control {

struct BaselineInputs {
  double generator_speed_rad_s = 0;
};

using BaselineOutputs = PowerDownRegulator::Outputs;

class BaselineController {
 public:
  using State = PowerDownRegulator::State;

  BaselineController(const ControllerConfig& config, const core::TurbineConfig& turbine,
                     double dt_s)
      : regulator_(config, turbine, dt_s) {}

  // Puts every internal state at the steady operating point (speed, pitch, torque), so that a
  // run starting from a trimmed plant starts without a transient.
  void initialise(double generator_speed_rad_s, double pitch_rad, double torque_n_m) {
    regulator_.initialise(generator_speed_rad_s, pitch_rad, torque_n_m);
  }
  BaselineOutputs step(const BaselineInputs& in) {
    return regulator_.step({in.generator_speed_rad_s, std::numeric_limits<double>::infinity()});
  }

  const TorqueLaw& torque_law() const { return regulator_.torque_law(); }
  const ControllerConfig& config() const { return regulator_.config(); }
  const State& state() const { return regulator_.state(); }
  const PowerDownRegulator& regulator() const { return regulator_; }

 private:
  PowerDownRegulator regulator_;
};

}  // namespace farm::control
