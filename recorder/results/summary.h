#pragma once
// Run metrics for summary.json: energy, extremes, channel statistics and the tower-base
// damage-equivalent load.
//
// DEL (1 Hz equivalent, Woehler exponent m):  DEL = (sum_i n_i S_i^m / N_eq)^(1/m),
// with ranges S_i and counts n_i (1 or 1/2) from ASTM E1049 rainflow counting and N_eq = the
// run's duration in seconds. m = 4 for a welded steel tower.
#include <nlohmann/json.hpp>
#include <vector>

#include "recorder/results/time_series.h"

namespace farm::sim {

struct RainflowCycle {
  double range = 0;
  double count = 0;  // 1 (full cycle) or 0.5 (half cycle)
};

std::vector<RainflowCycle> rainflow(const std::vector<double>& signal);
double damage_equivalent_load(const std::vector<double>& signal, double wohler_exponent,
                              double equivalent_cycles);

// Per-turbine metrics, accumulated at every control step (so they do not depend on how many
// rows a run writes): energy, extremes, time above the thrust limit, wind-estimate error, and
// the tower-base moment kept whole for the DEL.
class TurbineMetrics {
 public:
  explicit TurbineMetrics(double dt_s) : dt_s_(dt_s) {}
  // thrust_limit_n: +inf when there is none.
  void add(double power_w, double thrust_n, double thrust_estimate_n, double moment_n_m,
           double pitch_rad, double wind_m_s, double wind_estimate_m_s, double thrust_limit_n);
  nlohmann::json json(double duration_s) const;

 private:
  double dt_s_;
  long n_ = 0;
  double energy_j_ = 0, power_sum_w_ = 0, last_power_w_ = 0, max_power_w_ = 0;
  double max_thrust_n_ = 0, max_est_thrust_n_ = 0, max_moment_n_m_ = 0;
  double last_pitch_rad_ = 0, max_pitch_rate_rad_s_ = 0;
  double wind_sum_ = 0, wind_error_sq_ = 0;
  double above_limit_s_ = 0, min_limit_n_ = 0;
  bool has_limit_ = false;
  // Limit episodes: one starts whenever the limit takes a new value; from its first step at or
  // below 1.02 F_ref on, the peak F / F_ref and the time above 1.02 F_ref count.
  double episode_limit_n_ = 0;
  bool in_band_ = false, entered_band_ = false;
  double peak_after_band_ = 0, above_after_band_s_ = 0;
  std::vector<double> moment_n_m_;
};

// min/max/mean/std of every recorded channel.
nlohmann::json channel_statistics(const TimeSeries& series);

}  // namespace farm::sim
