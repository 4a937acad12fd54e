#include "turbine_agent/control/power_down_regulator.h"

#include <algorithm>
#include <cmath>

namespace farm::control {

namespace {
constexpr int kTablePoints = 2001;

GainScheduledPi::Parameters pitch_parameters(const ControllerConfig& c, double dt) {
  return {c.pitch.schedule_pitch_rad, c.pitch.kp_s,          c.pitch.ki,
          c.pitch.fine_pitch_rad,     c.pitch.max_pitch_rad, dt};
}
}  // namespace

PowerDownRegulator::PowerDownRegulator(const ControllerConfig& config,
                                       const core::TurbineConfig& turbine, double dt_s)
    : config_(config),
      dt_s_(dt_s),
      rated_power_w_(turbine.generator.rated_power_w),
      efficiency_(turbine.drivetrain.generator_efficiency),
      gearbox_ratio_(turbine.drivetrain.gearbox_ratio),
      max_torque_n_m_(turbine.generator.max_torque_n_m),
      max_torque_step_n_m_(turbine.generator.max_torque_rate_n_m_s * dt_s),
      torque_law_(make_torque_law(config, turbine)),
      speed_filter_(
          {config.speed_filter.corner_frequency_rad_s, config.speed_filter.damping_ratio, dt_s}),
      reference_filter_({config.down_regulator.speed_reference_corner_frequency_rad_s, dt_s}),
      pitch_pi_(pitch_parameters(config, dt_s)) {
  if (config.down_regulator.operating_point_gains) {
    const auto largest = [](const std::vector<double>& v) {
      double m = 0;
      for (double x : v) m = std::max(m, std::abs(x));
      return m;
    };
    const double f = config.down_regulator.max_gain_factor;
    tracking_gains_.emplace(OperatingPointPitchGains::Parameters{
        turbine.rotor.radius_m, turbine.air_density_kg_m3, turbine.drivetrain_inertia_kg_m2(),
        turbine.drivetrain.gearbox_ratio, turbine.drivetrain.generator_efficiency,
        config.down_regulator.pitch_damping_ratio,
        config.down_regulator.pitch_natural_frequency_rad_s, f * largest(config.pitch.kp_s),
        f * largest(config.pitch.ki), turbine.performance,
        config.speed_filter.corner_frequency_rad_s, config.speed_filter.damping_ratio,
        turbine.pitch.natural_frequency_rad_s, turbine.pitch.damping_ratio, dt_s,
        config.down_regulator.pitch_min_phase_margin_deg});
  }
  // P(omega) is strictly increasing from cut-in up to region 3, so sampling it gives the inverse.
  const double w0 = torque_law_.parameters().cut_in_generator_speed_rad_s;
  const double w1 = torque_law_.region3_speed_rad_s();
  for (int i = 0; i < kTablePoints; ++i) {
    const double w = w0 + (w1 - w0) * i / (kTablePoints - 1.0);
    table_speed_rad_s_.push_back(w);
    table_power_w_.push_back(i + 1 == kTablePoints ? rated_power_w_ : law_power_w(w));
  }
}

double PowerDownRegulator::law_power_w(double w) const {
  return efficiency_ * w * torque_law_.below_rated(w);
}

double PowerDownRegulator::speed_reference_rad_s(double p) const {
  const double rated_setpoint = config_.pitch.setpoint_generator_speed_rad_s;
  if (p >= rated_power_w_) return rated_setpoint;
  if (p <= 0) return table_speed_rad_s_.front();
  const auto it = std::upper_bound(table_power_w_.begin(), table_power_w_.end(), p);
  const std::size_t i = static_cast<std::size_t>(it - table_power_w_.begin());
  const double f = (p - table_power_w_[i - 1]) / (table_power_w_[i] - table_power_w_[i - 1]);
  const double w =
      table_speed_rad_s_[i - 1] + f * (table_speed_rad_s_[i] - table_speed_rad_s_[i - 1]);
  return std::min(w, rated_setpoint);
}

double PowerDownRegulator::tracking_torque_n_m(double w, double p) const {
  const double w_safe = std::max(w, torque_law_.parameters().cut_in_generator_speed_rad_s + 1e-3);
  return std::min(p / (efficiency_ * w_safe), torque_law_.below_rated(w));
}

void PowerDownRegulator::initialise(double generator_speed_rad_s, double pitch_rad,
                                    double torque_n_m) {
  speed_filter_.reset(generator_speed_rad_s);
  reference_filter_.reset(generator_speed_rad_s);
  pitch_pi_.reset(std::clamp(pitch_rad, config_.pitch.fine_pitch_rad, config_.pitch.max_pitch_rad));
  state_.last_pitch_rad = pitch_rad;
  state_.last_torque_n_m = torque_n_m;
  state_.last_valid_speed_rad_s = generator_speed_rad_s;
  state_.releasing = false;
  state_.last_greedy = true;
}

PowerDownRegulator::Outputs PowerDownRegulator::step(const Inputs& in) {
  double speed = in.generator_speed_rad_s;
  if (!std::isfinite(speed)) {
    ++state_.rejected_inputs;
    speed = state_.last_valid_speed_rad_s;
  }
  state_.last_valid_speed_rad_s = speed;

  Outputs out;
  out.filtered_generator_speed_rad_s = speed_filter_.step(speed);
  const double w = out.filtered_generator_speed_rad_s;
  const bool pitched =
      state_.last_pitch_rad >= config_.pitch.fine_pitch_rad + config_.pitch.switch_pitch_rad;
  const double p_dem = in.demanded_power_w;
  const bool below_rated_demand = p_dem < rated_power_w_;
  const double w_ref = below_rated_demand ? speed_reference_rad_s(p_dem)
                                          : config_.pitch.setpoint_generator_speed_rad_s;
  out.greedy = !below_rated_demand || (w < w_ref && !pitched);
  if (out.greedy && !state_.last_greedy) state_.releasing = true;
  if (!out.greedy || !pitched || w >= torque_law_.region3_speed_rad_s()) state_.releasing = false;
  state_.last_greedy = out.greedy;
  const bool pitching = pitched && !state_.releasing;

  double tau;
  if (out.greedy) {
    out.speed_reference_rad_s = config_.pitch.setpoint_generator_speed_rad_s;
    tau = torque_law_.torque(w, pitching);
    reference_filter_.reset(w);
  } else {
    out.speed_reference_rad_s = reference_filter_.step(w_ref);
    tau = tracking_torque_n_m(w, p_dem);
  }
  tau = std::clamp(tau, 0.0, max_torque_n_m_);
  out.torque_command_n_m = std::clamp(tau, state_.last_torque_n_m - max_torque_step_n_m_,
                                      state_.last_torque_n_m + max_torque_step_n_m_);

  const double e = out.speed_reference_rad_s - w;
  double theta;
  if (!out.greedy && tracking_gains_ && std::isfinite(in.wind_estimate_m_s)) {
    const auto g = tracking_gains_->gains(
        {in.wind_estimate_m_s, w / gearbox_ratio_, state_.last_pitch_rad, p_dem});
    theta = pitch_pi_.step_with_gains(e, g.kp_s, g.ki);
  } else {
    theta = pitch_pi_.step(e, state_.last_pitch_rad);
  }
  const double max_pitch_step = config_.pitch.max_rate_rad_s * dt_s_;
  out.pitch_command_rad = std::clamp(theta, state_.last_pitch_rad - max_pitch_step,
                                     state_.last_pitch_rad + max_pitch_step);
  out.region = out.greedy ? torque_law_.region(w, pitching) : 0.0;

  state_.last_pitch_rad = out.pitch_command_rad;
  state_.last_torque_n_m = out.torque_command_n_m;
  return out;
}

}  // namespace farm::control
