#pragma once
// Run metrics for summary.json: energy, extremes, channel statistics and the tower-base
// damage-equivalent load.
//
// DEL (1 Hz equivalent, Woehler exponent m):  DEL = (sum_i n_i S_i^m / N_eq)^(1/m),
// with ranges S_i and counts n_i (1 or 1/2) from ASTM E1049 rainflow counting and N_eq = the
// run's duration in seconds. m = 4 for a welded steel tower.
#include <nlohmann/json.hpp>
#include <vector>

#include "farmsim/lib/scenario.h"
#include "farmsim/lib/time_series.h"

namespace farm::sim {

struct RainflowCycle {
  double range = 0;
  double count = 0;  // 1 (full cycle) or 0.5 (half cycle)
};

std::vector<RainflowCycle> rainflow(const std::vector<double>& signal);
double damage_equivalent_load(const std::vector<double>& signal, double wohler_exponent,
                              double equivalent_cycles);

// The per-turbine metrics of one turbine's channels (dt_out: the recorded sample period).
nlohmann::json summarise_turbine(const TimeSeries& series, double dt_out, double duration_s);
nlohmann::json channel_statistics(const TimeSeries& series);
nlohmann::json summarise(const Scenario& scenario, const TimeSeries& series);

}  // namespace farm::sim
