#include "farmsim/lib/identification.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "farmsim/lib/simulation.h"
#include "plant/farm_plant.h"
#include "recorder/results/turbine_channels.h"
#include "turbine_agent/control/turbine_controller.h"

namespace farm::sim {

IdentificationResult identify_thrust_model(const core::TurbineConfig& turbine,
                                           const control::ControllerConfig& controller_cfg,
                                           const IdentificationSetup& su) {
  // The full controller with the thrust loop open (no limit): P_dem = P_ref, and the estimated
  // thrust is recorded beside the true one.
  control::TurbineController controller(controller_cfg, turbine, su.dt_s);
  plant::TurbineDynamics dyn(turbine);
  const auto trim =
      plant::trim(dyn, operating_law(controller.regulator(), su.power_from_w), su.wind_m_s);
  if (!trim.pitching) {
    throw std::runtime_error("identify: " + std::to_string(su.power_from_w) +
                             " W is not below the available power at this wind");
  }
  plant::FarmPlant plant({dyn}, {core::make_constant(su.wind_m_s)});
  plant.reset(0.0, {trim.x.begin(), trim.x.end()});
  const auto measure = [&plant]() {
    const auto y = plant.outputs(0);
    return std::pair{y, measurement_of(y)};
  };
  controller.initialise(measure().second, su.wind_m_s);

  IdentificationResult r;
  const long steps = std::lround(su.duration_s / su.dt_s);
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * su.dt_s;
    const double p_dem = t < su.step_time_s ? su.power_from_w : su.power_to_w;
    const auto [y, m] = measure();
    const auto u = controller.step(m, {p_dem, std::numeric_limits<double>::infinity()});
    plant.set_commands(0, u.pitch_command_rad, u.torque_command_n_m);
    r.time_s.push_back(t);
    r.true_thrust_n.push_back(y.aero.thrust_n);
    r.estimated_thrust_n.push_back(u.thrust_estimate_n);
    r.thrust_n.push_back(su.use_estimated_thrust ? u.thrust_estimate_n : y.aero.thrust_n);
    r.demanded_power_w.push_back(p_dem);
    if (k < steps) plant.advance_to(static_cast<double>(k + 1) * su.dt_s);
  }

  const std::size_t k0 = static_cast<std::size_t>(std::lround(su.step_time_s / su.dt_s));
  const double t0 = r.time_s[k0];
  const double f0 = r.thrust_n[k0];
  const double dp = su.power_to_w - su.power_from_w;
  // For a given B: the least-squares A and the residual sum of squares.
  auto fit = [&](double b) {
    double yg = 0, gg = 0;
    for (std::size_t k = k0; k < r.time_s.size(); ++k) {
      const double g = dp * (1.0 - std::exp(-b * (r.time_s[k] - t0))) / b;
      yg += (r.thrust_n[k] - f0) * g;
      gg += g * g;
    }
    const double a = yg / gg;
    double sse = 0;
    for (std::size_t k = k0; k < r.time_s.size(); ++k) {
      const double e = r.thrust_n[k] - f0 - a * dp * (1.0 - std::exp(-b * (r.time_s[k] - t0))) / b;
      sse += e * e;
    }
    return std::pair{a, sse};
  };
  double best_log_b = 0, best_sse = std::numeric_limits<double>::infinity();
  const double lo = std::log(1e-3), hi = std::log(20.0);
  for (int i = 0; i <= 400; ++i) {
    const double lb = lo + (hi - lo) * i / 400.0;
    const double sse = fit(std::exp(lb)).second;
    if (sse < best_sse) best_sse = sse, best_log_b = lb;
  }
  // Golden-section refinement around the best grid point.
  double a_lb = best_log_b - (hi - lo) / 400.0, b_lb = best_log_b + (hi - lo) / 400.0;
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 60; ++it) {
    const double c = b_lb - phi * (b_lb - a_lb), d = a_lb + phi * (b_lb - a_lb);
    if (fit(std::exp(c)).second < fit(std::exp(d)).second)
      b_lb = d;
    else
      a_lb = c;
  }
  r.model.b_per_s = std::exp(0.5 * (a_lb + b_lb));
  const auto [a_fit, sse] = fit(r.model.b_per_s);
  r.model.a_n_per_w_s = a_fit;
  double mean = 0;
  for (std::size_t k = k0; k < r.time_s.size(); ++k) mean += r.thrust_n[k] - f0;
  mean /= static_cast<double>(r.time_s.size() - k0);
  double sst = 0;
  for (std::size_t k = k0; k < r.time_s.size(); ++k) sst += std::pow(r.thrust_n[k] - f0 - mean, 2);
  r.r_squared = 1.0 - sse / sst;
  if (!(r.model.a_n_per_w_s > 0))
    throw std::runtime_error("identify: fitted gain A is not positive");
  r.initial_thrust_n = f0;
  r.final_thrust_n = r.thrust_n.back();
  for (std::size_t k = 0; k < r.time_s.size(); ++k) {
    const double tau = r.time_s[k] - t0;
    r.model_thrust_n.push_back(k < k0 ? r.thrust_n[k]
                                      : f0 + r.model.a_n_per_w_s * dp *
                                                 (1.0 - std::exp(-r.model.b_per_s * tau)) /
                                                 r.model.b_per_s);
  }
  return r;
}

}  // namespace farm::sim
