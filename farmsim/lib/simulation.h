#pragma once
// In-process simulation of one turbine: trimmed plant, baseline controller, lock-step sampling.
//
// Step k (t_k = k dt, computed from the integer k so time never accumulates rounding):
//   measure the plant at t_k -> controller step -> hold the commands -> integrate to t_{k+1}.
// Row k of the time series is the plant at t_k with the commands computed from it.
#include <functional>

#include <nlohmann/json.hpp>

#include "farmsim/lib/scenario.h"
#include "farmsim/lib/time_series.h"
#include "plant/trim/steady_state.h"
#include "turbine_agent/control/baseline_controller.h"

namespace farm::sim {

struct RunResult {
  TimeSeries series;
  nlohmann::json summary;
  plant::SteadyState initial;
};

using ProgressCallback = std::function<void(long step, long total_steps)>;

// The baseline controller's steady behaviour, for the trim.
plant::OperatingLaw baseline_operating_law(const control::BaselineController& controller);

RunResult run_scenario(const Scenario& scenario, const ProgressCallback& progress = {});

}  // namespace farm::sim
