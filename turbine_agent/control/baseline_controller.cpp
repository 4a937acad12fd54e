#include "turbine_agent/control/baseline_controller.h"

#include <algorithm>
#include <cmath>

namespace farm::control {

TorqueLaw make_torque_law(const ControllerConfig& c, const core::TurbineConfig& t) {
  TorqueLaw::Parameters p;
  p.region2_gain_n_m_s2 = c.torque.region2_gain_n_m_s2;
  p.cut_in_generator_speed_rad_s = c.torque.cut_in_generator_speed_rad_s;
  p.region2_generator_speed_rad_s = c.torque.region2_generator_speed_rad_s;
  p.rated_generator_speed_rad_s = t.generator.rated_generator_speed_rad_s;
  p.rated_speed_fraction = c.torque.rated_speed_fraction;
  p.slip = c.torque.slip;
  p.rated_power_w = t.generator.rated_power_w;
  p.generator_efficiency = t.drivetrain.generator_efficiency;
  p.max_torque_n_m = t.generator.max_torque_n_m;
  return TorqueLaw(p);
}

namespace {
GainScheduledPi::Parameters pitch_parameters(const ControllerConfig& c, double dt) {
  return {c.pitch.schedule_pitch_rad, c.pitch.kp_s,           c.pitch.ki,
          c.pitch.fine_pitch_rad,     c.pitch.max_pitch_rad, dt};
}
}  // namespace

BaselineController::BaselineController(const ControllerConfig& config,
                                       const core::TurbineConfig& turbine, double dt_s)
    : config_(config),
      dt_s_(dt_s),
      max_torque_n_m_(turbine.generator.max_torque_n_m),
      max_torque_step_n_m_(turbine.generator.max_torque_rate_n_m_s * dt_s),
      torque_law_(make_torque_law(config, turbine)),
      speed_filter_({config.speed_filter.corner_frequency_rad_s, config.speed_filter.damping_ratio,
                     dt_s}),
      pitch_pi_(pitch_parameters(config, dt_s)) {}

void BaselineController::initialise(double generator_speed_rad_s, double pitch_rad,
                                    double torque_n_m) {
  speed_filter_.reset(generator_speed_rad_s);
  pitch_pi_.reset(std::clamp(pitch_rad, config_.pitch.fine_pitch_rad, config_.pitch.max_pitch_rad));
  state_.last_pitch_rad = pitch_rad;
  state_.last_torque_n_m = torque_n_m;
  state_.last_valid_speed_rad_s = generator_speed_rad_s;
}

BaselineOutputs BaselineController::step(const BaselineInputs& in) {
  double speed = in.generator_speed_rad_s;
  if (!std::isfinite(speed)) {
    ++state_.rejected_inputs;
    speed = state_.last_valid_speed_rad_s;
  }
  state_.last_valid_speed_rad_s = speed;

  BaselineOutputs out;
  out.filtered_generator_speed_rad_s = speed_filter_.step(speed);
  const double w = out.filtered_generator_speed_rad_s;
  const bool pitching =
      state_.last_pitch_rad >= config_.pitch.fine_pitch_rad + config_.pitch.switch_pitch_rad;

  const double tau = std::clamp(torque_law_.torque(w, pitching), 0.0, max_torque_n_m_);
  out.torque_command_n_m = std::clamp(tau, state_.last_torque_n_m - max_torque_step_n_m_,
                                      state_.last_torque_n_m + max_torque_step_n_m_);

  const double e = config_.pitch.setpoint_generator_speed_rad_s - w;
  const double theta = pitch_pi_.step(e, state_.last_pitch_rad);
  const double max_pitch_step = config_.pitch.max_rate_rad_s * dt_s_;
  out.pitch_command_rad = std::clamp(theta, state_.last_pitch_rad - max_pitch_step,
                                     state_.last_pitch_rad + max_pitch_step);
  out.region = torque_law_.region(w, pitching);

  state_.last_pitch_rad = out.pitch_command_rad;
  state_.last_torque_n_m = out.torque_command_n_m;
  return out;
}

}  // namespace farm::control
