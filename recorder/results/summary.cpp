#include "recorder/results/summary.h"

#include <algorithm>
#include <cmath>

namespace farm::sim {

std::vector<RainflowCycle> rainflow(const std::vector<double>& signal) {
  // Reduce to turning points first; plateaus and monotone runs carry no cycles.
  std::vector<double> tp;
  for (double v : signal) {
    if (!tp.empty() && v == tp.back()) continue;
    if (tp.size() >= 2 && (tp.back() - tp[tp.size() - 2]) * (v - tp.back()) > 0) {
      tp.back() = v;
    } else {
      tp.push_back(v);
    }
  }
  std::vector<RainflowCycle> cycles;
  std::vector<double> stack;
  for (double v : tp) {
    stack.push_back(v);
    while (stack.size() >= 3) {
      const std::size_t n = stack.size();
      const double x = std::abs(stack[n - 1] - stack[n - 2]);
      const double y = std::abs(stack[n - 2] - stack[n - 3]);
      if (x < y) break;
      if (n == 3) {
        cycles.push_back({y, 0.5});
        stack.erase(stack.begin());
      } else {
        cycles.push_back({y, 1.0});
        stack.erase(stack.end() - 3, stack.end() - 1);
      }
    }
  }
  for (std::size_t i = 1; i < stack.size(); ++i) {
    cycles.push_back({std::abs(stack[i] - stack[i - 1]), 0.5});
  }
  return cycles;
}

double damage_equivalent_load(const std::vector<double>& signal, double m, double n_eq) {
  double damage = 0.0;
  for (const auto& c : rainflow(signal)) damage += c.count * std::pow(c.range, m);
  return n_eq > 0 ? std::pow(damage / n_eq, 1.0 / m) : 0.0;
}

namespace {
constexpr double kTowerWohlerExponent = 4.0;
}  // namespace

void TurbineMetrics::add(double power_w, double thrust_n, double thrust_est_n, double moment_n_m,
                         double pitch_rad, double wind, double wind_est, double limit_n) {
  if (n_ > 0) {
    energy_j_ += 0.5 * (power_w + last_power_w_) * dt_s_;  // trapezoidal
    max_pitch_rate_rad_s_ =
        std::max(max_pitch_rate_rad_s_, std::abs(pitch_rad - last_pitch_rad_) / dt_s_);
    max_power_w_ = std::max(max_power_w_, power_w);
    max_thrust_n_ = std::max(max_thrust_n_, thrust_n);
    max_est_thrust_n_ = std::max(max_est_thrust_n_, thrust_est_n);
    max_moment_n_m_ = std::max(max_moment_n_m_, moment_n_m);
  } else {
    max_power_w_ = power_w, max_thrust_n_ = thrust_n, max_est_thrust_n_ = thrust_est_n;
    max_moment_n_m_ = moment_n_m;
  }
  if (std::isfinite(limit_n)) {
    min_limit_n_ = has_limit_ ? std::min(min_limit_n_, limit_n) : limit_n;
    has_limit_ = true;
    if (thrust_n > 1.02 * limit_n) above_limit_s_ += dt_s_;  // more than 2 % above the limit
    if (limit_n != episode_limit_n_) episode_limit_n_ = limit_n, in_band_ = false;
    if (!in_band_ && thrust_n <= 1.02 * limit_n) in_band_ = entered_band_ = true;
    if (in_band_) {
      peak_after_band_ = std::max(peak_after_band_, thrust_n / limit_n);
      if (thrust_n > 1.02 * limit_n) above_after_band_s_ += dt_s_;
    }
  }
  power_sum_w_ += power_w;
  wind_sum_ += wind;
  wind_error_sq_ += (wind_est - wind) * (wind_est - wind);
  moment_cycles_.add(moment_n_m, [this](const RainflowCycle& c) {
    moment_damage_ += c.count * std::pow(c.range, kTowerWohlerExponent);
  });
  last_power_w_ = power_w;
  last_pitch_rad_ = pitch_rad;
  ++n_;
}

nlohmann::json TurbineMetrics::json(double duration_s) const {
  nlohmann::json t;
  const double n = static_cast<double>(std::max(n_, 1L));
  t["mean_power_MW"] = power_sum_w_ / n * 1e-6;
  t["energy_MWh"] = energy_j_ / 3.6e9;
  t["max_power_MW"] = max_power_w_ * 1e-6;
  t["max_thrust_kN"] = max_thrust_n_ * 1e-3;
  t["max_true_thrust_kN"] = max_thrust_n_ * 1e-3;
  t["max_est_thrust_kN"] = max_est_thrust_n_ * 1e-3;
  t["max_tower_base_moment_kNm"] = max_moment_n_m_ * 1e-3;
  double damage = moment_damage_;
  moment_cycles_.finish([&damage](const RainflowCycle& c) {
    damage += c.count * std::pow(c.range, kTowerWohlerExponent);
  });
  const double del_n_m =
      duration_s > 0 ? std::pow(damage / duration_s, 1.0 / kTowerWohlerExponent) : 0.0;
  t["tower_base_DEL_kNm"] = del_n_m * 1e-3;
  t["tower_base_DEL_wohler_exponent"] = kTowerWohlerExponent;
  t["max_pitch_rate_deg_s"] = max_pitch_rate_rad_s_ * 180.0 / 3.14159265358979323846;
  t["wind_estimate_rmse_m_s"] = std::sqrt(wind_error_sq_ / n);
  t["mean_wind_m_s"] = wind_sum_ / n;
  if (has_limit_) {
    t["thrust_limit_kN"] = min_limit_n_ * 1e-3;
  } else {
    t["thrust_limit_kN"] = nullptr;
  }
  t["time_above_limit_s"] = above_limit_s_;
  if (entered_band_) {
    t["thrust_peak_after_band"] = peak_after_band_;
  } else {
    t["thrust_peak_after_band"] = nullptr;
  }
  t["time_above_limit_after_band_s"] = above_after_band_s_;
  return t;
}

nlohmann::json channel_statistics(const TimeSeries& ts) {
  nlohmann::json ch;
  for (std::size_t i = 0; i < ts.names().size(); ++i) {
    if (ts.names()[i] == "Time_s") continue;
    const ChannelStats& c = ts.statistics()[i];
    ch[ts.names()[i]] = {{"min", c.min}, {"max", c.max}, {"mean", c.mean()}, {"std", c.std_dev()}};
  }
  return ch;
}

}  // namespace farm::sim
