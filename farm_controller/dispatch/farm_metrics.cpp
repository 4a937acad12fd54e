#include "farm_controller/dispatch/farm_metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace farm::farmctl {

FarmMetricsAccumulator::FarmMetricsAccumulator(double sample_period_s, const FarmMetricsOptions& o)
    : dt_s_(sample_period_s), o_(o) {
  if (!std::isfinite(dt_s_) || !(dt_s_ > 0)) {
    throw std::invalid_argument("compute_farm_metrics: sample period must be > 0 s");
  }
  if (!std::isfinite(o.from_s)) throw std::invalid_argument("compute_farm_metrics: from_s");
  every_ = samples_per_pjm_interval(dt_s_);
}

void FarmMetricsAccumulator::add(double demand_w, double power_w, double redistributed_w) {
  const auto check = [&](double v, const char* what) {
    if (!std::isfinite(v)) {
      throw std::invalid_argument(std::string("compute_farm_metrics: ") + what + ": sample " +
                                  std::to_string(k_) + " is not finite");
    }
  };
  check(demand_w, "demand");
  check(power_w, "power");
  check(redistributed_w, "redistributed power");
  const long k = k_++;
  if (first_ < 0) {
    if (static_cast<double>(k) * dt_s_ < o_.from_s) return;
    first_ = k;
  }
  const double e = power_w - demand_w;
  demand_j_ += demand_w * dt_s_;
  energy_j_ += power_w * dt_s_;
  redistributed_j_ += redistributed_w * dt_s_;
  sq_w2_ += e * e;
  max_abs_w_ = std::max(max_abs_w_, std::abs(e));
  if (every_ > 0 && (k - first_) % every_ == 0) {
    grid_demand_w_.push_back(demand_w);
    grid_power_w_.push_back(power_w);
    any_demand_on_grid_ = any_demand_on_grid_ || demand_w != 0.0;
  }
}

FarmMetrics FarmMetricsAccumulator::metrics() const {
  FarmMetrics m;
  m.samples = first_ < 0 ? 0 : k_ - first_;
  constexpr double kJoulePerMwh = 3.6e9;
  m.demand_energy_mwh = demand_j_ / kJoulePerMwh;
  m.energy_mwh = energy_j_ / kJoulePerMwh;
  m.redistributed_energy_mwh = redistributed_j_ / kJoulePerMwh;
  m.power_rmse_mw = m.samples > 0 ? std::sqrt(sq_w2_ / static_cast<double>(m.samples)) / 1e6 : 0.0;
  m.max_abs_error_mw = max_abs_w_ / 1e6;
  // Without a grid or a demand on it there is no score (nullopt), not an error.
  if (any_demand_on_grid_)
    m.pjm_score = compute_pjm_score_on_grid(grid_demand_w_, grid_power_w_, o_.pjm);
  return m;
}

FarmMetrics compute_farm_metrics(const FarmSeries& s, const FarmMetricsOptions& o) {
  FarmMetricsAccumulator acc(s.sample_period_s, o);
  if (s.demand_w.size() != s.power_w.size() ||
      (!s.redistributed_w.empty() && s.redistributed_w.size() != s.power_w.size())) {
    throw std::invalid_argument("compute_farm_metrics: series of different lengths");
  }
  for (std::size_t k = 0; k < s.power_w.size(); ++k) {
    acc.add(s.demand_w[k], s.power_w[k], s.redistributed_w.empty() ? 0.0 : s.redistributed_w[k]);
  }
  return acc.metrics();
}

}  // namespace farm::farmctl
