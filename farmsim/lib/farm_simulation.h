#pragma once
// In-process simulation of a farm: N trimmed turbines in one CVODE state, one TurbineController
// per turbine, wakes coupled through delayed thrust coefficients (DynamicWakeCoupling).
//
// Step k (t_k = k dt):  every `wake_every` steps the wakes are re-evaluated with the delayed
// filtered Cts and the wind ratios updated; then each turbine is measured, its controller steps
// with its references at t_k, its live Ct feeds the wake filter; then the plant integrates to
// t_{k+1}. The start is the steady state of the whole farm: the wake model's sequential solution
// with each turbine on its closed-loop trim at its own waked wind. The Recorder takes every
// step's samples; `output` says where its series go (recorder/results/time_series.h).
#include <functional>

#include "recorder/results/farm_run_result.h"
#include "scenario/farm_scenario.h"

namespace farm::sim {

FarmRunResult run_farm_scenario(const FarmScenario& scenario, const SeriesOutput& output,
                                const std::function<void(long, long)>& progress = {});

}  // namespace farm::sim
