#pragma once
// The farm's power-tracking metrics (summary.json `farm`), accumulated sample by sample.
//
// Series sampled every dt (rectangle rule: sample k stands for [t_k, t_k + dt), as the
// controller holds its outputs between steps), over the samples k with k dt >= from_s:
//   demand_energy_MWh = sum D_k dt / 3.6e9,   energy_MWh = sum P_k dt / 3.6e9
//   power_rmse_MW     = sqrt(mean (P_k - D_k)^2) / 1e6,   max_abs_error_MW = max |P_k - D_k| / 1e6
//   redistributed_energy_MWh = sum X_k dt / 3.6e9  (X the dispatcher's redistributed power)
//   pjm_score: the PJM performance score (pjm_score.h) with Reg = D, Resp = P, when the window is
//   long enough, dt divides 10 s and D is not zero on the whole 10 s grid.
//
// Memory: the sums are running; of the samples, the accumulator keeps only the PJM score's 10 s
// grid of D and P (16 B per 10 s of run), because the score's normalisation, mean|Reg|, is taken
// over the whole test and is known only at its end. A 24 h run holds 138 kB.
//
// Errors: a sample period not > 0 s or a non-finite from_s throw std::invalid_argument at
// construction; a non-finite sample throws std::invalid_argument naming the sample's index.
#include <cstddef>
#include <optional>
#include <vector>

#include "farm_controller/dispatch/pjm_score.h"

namespace farm::farmctl {

struct FarmMetricsOptions {
  double from_s = 0;  // skip the samples before (the initial transient); sample k is at k dt
  PjmParameters pjm;
};

struct FarmMetrics {
  double demand_energy_mwh = 0;
  double energy_mwh = 0;
  double power_rmse_mw = 0;
  double max_abs_error_mw = 0;
  double redistributed_energy_mwh = 0;
  // nullopt: window shorter than 600 s, a sample period that does not divide 10 s, or a demand
  // that is zero on the whole 10 s grid.
  std::optional<PjmScore> pjm_score;
  long samples = 0;
};

class FarmMetricsAccumulator {
 public:
  FarmMetricsAccumulator(double sample_period_s, const FarmMetricsOptions& o = {});

  // Sample k = the number of samples added before it.
  void add(double demand_w, double power_w, double redistributed_w = 0);
  FarmMetrics metrics() const;

  // Samples held for the PJM score (the 10 s grid after from_s), for memory checks.
  std::size_t held_samples() const { return grid_demand_w_.size(); }

 private:
  double dt_s_;
  FarmMetricsOptions o_;
  long every_ = 0;  // samples per 10 s, 0 if dt does not divide 10 s
  long k_ = 0, first_ = -1;
  double demand_j_ = 0, energy_j_ = 0, redistributed_j_ = 0, sq_w2_ = 0, max_abs_w_ = 0;
  bool any_demand_on_grid_ = false;
  std::vector<double> grid_demand_w_, grid_power_w_;
};

// The same metrics of whole series (for studies and tests).
struct FarmSeries {
  double sample_period_s = 0;
  std::vector<double> demand_w;
  std::vector<double> power_w;
  std::vector<double> redistributed_w;  // may be empty (counts as 0)
};

// Throws std::invalid_argument as the accumulator does, and for series of different lengths.
FarmMetrics compute_farm_metrics(const FarmSeries& s, const FarmMetricsOptions& o = {});

}  // namespace farm::farmctl
