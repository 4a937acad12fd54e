#pragma once
// In-process simulation of a farm: N trimmed turbines in one CVODE state, one TurbineController
// per turbine, wakes coupled through delayed thrust coefficients (DynamicWakeCoupling).
//
// Step k (t_k = k dt):  every `wake_every` steps the wakes are re-evaluated with the delayed
// filtered Cts and the wind ratios updated; then each turbine is measured, its controller steps
// with its references at t_k, its live Ct feeds the wake filter; then the plant integrates to
// t_{k+1}. The start is the steady state of the whole farm: the wake model's sequential solution
// with each turbine on its closed-loop trim at its own waked wind.
#include <array>
#include <functional>
#include <vector>

#include <nlohmann/json.hpp>

#include "farmsim/lib/farm_scenario.h"
#include "farmsim/lib/time_series.h"

namespace farm::sim {

struct FarmRunResult {
  TimeSeries farm{std::vector<std::string>{}};  // Time_s, FarmPwr_kW, FarmPwrRef_kW, ...
  std::vector<TimeSeries> turbines;             // one per turbine, the single-turbine channels
  nlohmann::json summary;
  // Hub-height wind on a grid around the layout at the end of the run, for the layout plot
  // (x_m, y_m, wind_m_s per point); empty for farms of more than 30 turbines.
  std::vector<std::array<double, 3>> wake_field;
  std::uint64_t hash() const;  // over every series, in order
};

FarmRunResult run_farm_scenario(const FarmScenario& scenario,
                                const std::function<void(long, long)>& progress = {});

}  // namespace farm::sim
