#pragma once
// Run metrics for summary.json: energy, extremes, channel statistics and the tower-base
// damage-equivalent load.
//
// DEL (1 Hz equivalent, Woehler exponent m):  DEL = (sum_i n_i S_i^m / N_eq)^(1/m),
// with ranges S_i and counts n_i (1 or 1/2) from ASTM E1049 rainflow counting and N_eq = the
// run's duration in seconds. m = 4 for a welded steel tower.
#include <nlohmann/json.hpp>

#include <cmath>
#include <vector>

#include "recorder/results/time_series.h"

namespace farm::sim {

struct RainflowCycle {
  double range = 0;
  double count = 0;  // 1 (full cycle) or 0.5 (half cycle)
};

// Batch count over a whole signal: turning points, then the three-point stack.
std::vector<RainflowCycle> rainflow(const std::vector<double>& signal);
double damage_equivalent_load(const std::vector<double>& signal, double wohler_exponent,
                              double equivalent_cycles);

// The same count, one sample at a time: gives the cycles rainflow() gives on the same signal, in
// the same order. A sample that repeats the last turning point or continues its direction only
// moves that point; a reversal fixes it and pushes it on the turning-point stack (ASTM E1049):
// while the newest range X = |s_n - s_{n-1}| is at least the one before, Y = |s_{n-1} - s_{n-2}|,
// Y is counted (a half cycle when it holds the stack's first point, which then goes; a full
// cycle otherwise, its two points removed). What stays on the stack at the end, the residue, is
// counted as half cycles. Memory: the stack (the residue so far), not the signal.
class RainflowCounter {
 public:
  // `on_cycle(const RainflowCycle&)` for every cycle closed by `v`.
  template <class OnCycle>
  void add(double v, OnCycle&& on_cycle) {
    if (has_pending_ && v == pending_) return;
    if (has_pending_ && has_last_fixed_ && (pending_ - last_fixed_) * (v - pending_) > 0) {
      pending_ = v;  // the same direction: the turning point moves on
      return;
    }
    if (has_pending_) {
      push(pending_, on_cycle);
      last_fixed_ = pending_;
      has_last_fixed_ = true;
    }
    pending_ = v;
    has_pending_ = true;
  }
  // The cycles still to come at the end of the signal: those the last turning point closes,
  // then the residue's half cycles. Leaves the counter as it is (more samples may follow).
  template <class OnCycle>
  void finish(OnCycle&& on_cycle) const {
    RainflowCounter end = *this;
    if (end.has_pending_) end.push(end.pending_, on_cycle);
    for (std::size_t i = 1; i < end.stack_.size(); ++i)
      on_cycle(RainflowCycle{std::abs(end.stack_[i] - end.stack_[i - 1]), 0.5});
  }
  std::size_t stack_size() const { return stack_.size(); }

 private:
  template <class OnCycle>
  void push(double v, OnCycle& on_cycle) {
    stack_.push_back(v);
    while (stack_.size() >= 3) {
      const std::size_t n = stack_.size();
      const double x = std::abs(stack_[n - 1] - stack_[n - 2]);
      const double y = std::abs(stack_[n - 2] - stack_[n - 3]);
      if (x < y) break;
      if (n == 3) {
        on_cycle(RainflowCycle{y, 0.5});
        stack_.erase(stack_.begin());
      } else {
        on_cycle(RainflowCycle{y, 1.0});
        stack_.erase(stack_.end() - 3, stack_.end() - 1);
      }
    }
  }
  std::vector<double> stack_;
  double pending_ = 0, last_fixed_ = 0;
  bool has_pending_ = false, has_last_fixed_ = false;
};

// Per-turbine metrics, accumulated at every control step (so they do not depend on how many
// rows a run writes): energy, extremes, time above the thrust limit, wind-estimate error, and
// the tower-base moment's rainflow count for the DEL (RainflowCounter: the damage sum_i n_i S_i^m
// is added up as the cycles close, in the order damage_equivalent_load adds them, so the DEL is
// the batch one, bit for bit, and memory does not grow with the run).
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
  RainflowCounter moment_cycles_;
  double moment_damage_ = 0;  // sum of n_i S_i^4 over the cycles closed so far
};

// min/max/mean/std of every recorded channel but Time_s, from the series' streaming statistics
// (ChannelStats: mean as a pass over the column gives it; std by Welford's update).
nlohmann::json channel_statistics(const TimeSeries& series);

}  // namespace farm::sim
