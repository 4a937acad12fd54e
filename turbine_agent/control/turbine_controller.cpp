#include "turbine_agent/control/turbine_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace farm::control {

namespace {
constexpr std::size_t kMaxBufferedEvents = 1000;
// Beyond any operating wind (cut-out is 25 m/s): an estimate above it is a diverged estimator.
constexpr double kMaxWindEstimate_m_s = 50.0;

double cp_max_at(const core::PerformanceSurface& s, double pitch) {
  double best = 0;
  const int n = 2000;
  for (int i = 0; i <= n; ++i) {
    best = std::max(best, s.cp(pitch, s.tsr_min() + (s.tsr_max() - s.tsr_min()) * i / n));
  }
  return best;
}
}  // namespace

TurbineController::TurbineController(const ControllerConfig& config,
                                     const core::TurbineConfig& turbine, double dt_s)
    : config_(config),
      half_rho_area_eta_cp_(0.5 * turbine.air_density_kg_m3 * turbine.rotor_area_m2() *
                            turbine.drivetrain.generator_efficiency *
                            cp_max_at(*turbine.performance, config.pitch.fine_pitch_rad)),
      rated_power_w_(turbine.generator.rated_power_w),
      design_(design_thrust_loop(config.thrust.design_model(), config.thrust.damping_ratio)),
      estimator_({config.wind_estimator.gamma_m_rad, config.wind_estimator.beta_m_rad_s,
                  turbine.rotor.radius_m, turbine.air_density_kg_m3,
                  turbine.drivetrain_inertia_kg_m2(), turbine.drivetrain.gearbox_ratio, dt_s,
                  kMaxWindEstimate_m_s, turbine.performance}),
      thrust_estimator_({turbine.rotor.radius_m, turbine.air_density_kg_m3,
                         config.thrust.calibration, turbine.performance}),
      thrust_controller_({design_.kp_w_per_n, design_.ki_w_per_n_s,
                          config.thrust.min_demanded_power_w, dt_s, config.thrust.thrust_margin,
                          config.thrust.feedforward_corner_frequency_rad_s}),
      regulator_(config, turbine, dt_s) {
  if (config.thrust.model != "paper" && config.thrust.feedforward) {
    SteadyThrustMap::Parameters p;
    p.rotor_radius_m = turbine.rotor.radius_m;
    p.air_density_kg_m3 = turbine.air_density_kg_m3;
    p.generator_efficiency = turbine.drivetrain.generator_efficiency;
    p.gearbox_ratio = turbine.drivetrain.gearbox_ratio;
    p.fine_pitch_rad = config.pitch.fine_pitch_rad;
    p.max_pitch_rad = config.pitch.max_pitch_rad;
    p.calibration = config.thrust.calibration;
    p.performance = turbine.performance;
    thrust_map_.emplace(p, regulator_);
  }
}

std::pair<double, double> TurbineController::thrust_gains(double v) const {
  const auto& t = config_.thrust;
  const auto& xs = t.schedule_wind_m_s;
  if (t.model == "paper" || xs.empty()) return {design_.kp_w_per_n, design_.ki_w_per_n_s};
  if (!(v > xs.front())) return {t.schedule_kp_w_per_n.front(), t.schedule_ki_w_per_n_s.front()};
  if (v >= xs.back()) return {t.schedule_kp_w_per_n.back(), t.schedule_ki_w_per_n_s.back()};
  const std::size_t i =
      static_cast<std::size_t>(std::upper_bound(xs.begin(), xs.end(), v) - xs.begin());
  const double w = (v - xs[i - 1]) / (xs[i] - xs[i - 1]);
  const auto lerp = [&](const std::vector<double>& y) { return y[i - 1] + w * (y[i] - y[i - 1]); };
  return {lerp(t.schedule_kp_w_per_n), lerp(t.schedule_ki_w_per_n_s)};
}

double TurbineController::feedforward_power_w(double f_ref, double v) const {
  if (!thrust_map_ || !std::isfinite(f_ref) || !std::isfinite(v)) {
    return SwitchingThrustController::kNoFeedforward;
  }
  return thrust_map_->inverse_power_w(thrust_controller_.thrust_target_n(f_ref), v);
}

double TurbineController::available_power_w(double v) const {
  return std::min(rated_power_w_, half_rho_area_eta_cp_ * v * v * v);
}

void TurbineController::initialise(const TurbineMeasurement& m, double wind_m_s, double u_w) {
  last_valid_measurement_ = m;
  estimator_.initialise(wind_m_s, m.rotor_speed_rad_s);
  thrust_controller_.initialise_holding(u_w);
  pending_hold_u_w_ = u_w;
  regulator_.initialise(m.generator_speed_rad_s, m.pitch_rad, m.generator_torque_n_m);
}

void TurbineController::reject(const std::string& what, double value) {
  ++rejected_references_;
  if (events_.size() < kMaxBufferedEvents) events_.push_back({step_, what, value});
}

std::vector<ControllerEvent> TurbineController::take_events() {
  std::vector<ControllerEvent> out;
  out.swap(events_);
  return out;
}

TurbineControllerOutputs TurbineController::step(const TurbineMeasurement& measured,
                                                 const TurbineReferences& r) {
  TurbineMeasurement m = measured;
  bool rejected = false;
  auto hold = [&rejected](double& value, double last) {
    if (!std::isfinite(value)) value = last, rejected = true;
  };
  hold(m.rotor_speed_rad_s, last_valid_measurement_.rotor_speed_rad_s);
  hold(m.generator_speed_rad_s, last_valid_measurement_.generator_speed_rad_s);
  hold(m.generator_torque_n_m, last_valid_measurement_.generator_torque_n_m);
  hold(m.pitch_rad, last_valid_measurement_.pitch_rad);
  hold(m.electrical_power_w, last_valid_measurement_.electrical_power_w);
  if (rejected) ++rejected_measurements_;
  last_valid_measurement_ = m;

  TurbineReferences ref =
      have_valid_ ? last_valid_
                  : TurbineReferences{rated_power_w_, std::numeric_limits<double>::infinity()};
  if (std::isfinite(r.power_w) && r.power_w >= 0) {
    ref.power_w = r.power_w;
  } else {
    reject("power reference must be finite and >= 0 W", r.power_w);
  }
  if (!std::isnan(r.thrust_limit_n) && r.thrust_limit_n > 0) {
    ref.thrust_limit_n = r.thrust_limit_n;
  } else {
    reject("thrust limit must be > 0 N (or +inf for none)", r.thrust_limit_n);
  }
  last_valid_ = ref;
  have_valid_ = true;

  TurbineControllerOutputs out;
  out.power_reference_w = ref.power_w;
  out.thrust_limit_n = ref.thrust_limit_n;
  out.wind_estimate_m_s =
      estimator_.step({m.rotor_speed_rad_s, m.generator_torque_n_m, m.pitch_rad});
  out.thrust_estimate_n =
      thrust_estimator_.thrust_n(out.wind_estimate_m_s, m.rotor_speed_rad_s, m.pitch_rad);
  out.available_power_w = available_power_w(out.wind_estimate_m_s);

  const auto [kp, ki] = thrust_gains(out.wind_estimate_m_s);
  const double p_ff = feedforward_power_w(ref.thrust_limit_n, out.wind_estimate_m_s);
  if (pending_hold_u_w_ > 0 && std::isfinite(p_ff)) {
    // A trimmed constrained start: the part of u the feed-forward gives is not the integral's.
    thrust_controller_.initialise_holding(pending_hold_u_w_, ref.power_w, p_ff);
  }
  pending_hold_u_w_ = 0;
  const auto t = thrust_controller_.step({ref.power_w, ref.thrust_limit_n, out.thrust_estimate_n,
                                          out.available_power_w, p_ff, kp, ki});
  out.demanded_power_w = t.demanded_power_w;
  out.u_w = t.u_w;
  out.feedforward_u_w = t.feedforward_u_w;
  out.mode = t.mode;

  const auto d =
      regulator_.step({m.generator_speed_rad_s, out.demanded_power_w, out.wind_estimate_m_s});
  out.pitch_command_rad = d.pitch_command_rad;
  out.torque_command_n_m = d.torque_command_n_m;
  out.greedy = d.greedy;
  out.region = d.region;
  ++step_;
  return out;
}

}  // namespace farm::control
