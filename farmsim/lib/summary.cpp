#include "farmsim/lib/summary.h"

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
nlohmann::json stats(const std::vector<double>& v) {
  double sum = 0, lo = v.empty() ? 0 : v[0], hi = lo;
  for (double x : v) {
    sum += x;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  const double mean = v.empty() ? 0 : sum / static_cast<double>(v.size());
  double var = 0;
  for (double x : v) var += (x - mean) * (x - mean);
  const double sd = v.size() > 1 ? std::sqrt(var / static_cast<double>(v.size() - 1)) : 0.0;
  return {{"min", lo}, {"max", hi}, {"mean", mean}, {"std", sd}};
}
}  // namespace

nlohmann::json summarise_turbine(const TimeSeries& ts, double dt_out, double duration_s) {
  const auto& time = ts.column("Time_s");
  const auto& power_kw = ts.column("GenPwr_kW");
  // Trapezoidal energy of the recorded power.
  double energy_kwh = 0;
  for (std::size_t i = 1; i < power_kw.size(); ++i) {
    energy_kwh += 0.5 * (power_kw[i] + power_kw[i - 1]) * (time[i] - time[i - 1]) / 3600.0;
  }
  const auto& pitch = ts.column("BldPitch_deg");
  double max_rate = 0;
  for (std::size_t i = 1; i < pitch.size(); ++i) {
    max_rate = std::max(max_rate, std::abs(pitch[i] - pitch[i - 1]) / dt_out);
  }
  const auto& thrust = ts.column("RotThrust_kN");
  const auto& moment = ts.column("TwrBsMyt_kNm");
  nlohmann::json t;
  t["mean_power_MW"] = stats(power_kw)["mean"].get<double>() * 1e-3;
  t["energy_MWh"] = energy_kwh * 1e-3;
  t["max_power_MW"] = *std::max_element(power_kw.begin(), power_kw.end()) * 1e-3;
  t["max_thrust_kN"] = *std::max_element(thrust.begin(), thrust.end());
  t["max_tower_base_moment_kNm"] = *std::max_element(moment.begin(), moment.end());
  t["tower_base_DEL_kNm"] = damage_equivalent_load(moment, 4.0, duration_s);
  t["tower_base_DEL_wohler_exponent"] = 4.0;
  t["max_pitch_rate_deg_s"] = max_rate;
  t["max_true_thrust_kN"] = t["max_thrust_kN"];
  const auto& thrust_est = ts.column("ThrustEst_kN");
  t["max_est_thrust_kN"] = *std::max_element(thrust_est.begin(), thrust_est.end());
  const auto& wind = ts.column("Wind_m_s");
  const auto& wind_est = ts.column("WindEst_m_s");
  double sq = 0;
  for (std::size_t i = 0; i < wind.size(); ++i)
    sq += (wind_est[i] - wind[i]) * (wind_est[i] - wind[i]);
  t["wind_estimate_rmse_m_s"] = std::sqrt(sq / static_cast<double>(wind.size()));
  t["mean_wind_m_s"] = stats(wind)["mean"];
  const auto& names = ts.names();
  if (std::find(names.begin(), names.end(), "ThrustLim_kN") != names.end()) {
    const auto& lim = ts.column("ThrustLim_kN");
    // Time with the true thrust more than 2 % above the limit.
    double above = 0;
    for (std::size_t i = 0; i < lim.size(); ++i)
      if (thrust[i] > 1.02 * lim[i]) above += dt_out;
    t["thrust_limit_kN"] = *std::min_element(lim.begin(), lim.end());
    t["time_above_limit_s"] = above;
  } else {
    t["thrust_limit_kN"] = nullptr;
    t["time_above_limit_s"] = 0.0;
  }
  return t;
}

nlohmann::json channel_statistics(const TimeSeries& ts) {
  nlohmann::json ch;
  for (std::size_t i = 0; i < ts.names().size(); ++i) {
    if (ts.names()[i] != "Time_s") ch[ts.names()[i]] = stats(ts.columns()[i]);
  }
  return ch;
}

nlohmann::json summarise(const Scenario& s, const TimeSeries& ts) {
  nlohmann::json j;
  nlohmann::json t = summarise_turbine(ts, s.control_step_s * s.output_every, s.duration_s);
  t["id"] = 1;
  t["type"] = s.turbine.name;
  j["turbines"] = nlohmann::json::array({t});
  j["duration_s"] = s.duration_s;
  j["control_step_s"] = s.control_step_s;
  j["steps"] = s.steps;
  j["channels"] = channel_statistics(ts);
  return j;
}

}  // namespace farm::sim
