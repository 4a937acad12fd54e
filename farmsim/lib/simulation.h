#pragma once
// In-process simulation of one turbine: trimmed plant and the paper's TurbineController.
//
// Step k (t_k = k dt, computed from the integer k so time never accumulates rounding):
//   measure the plant at t_k -> controller step with the references at t_k -> hold the
//   commands -> integrate to t_{k+1}.
// Row k of the time series is the plant at t_k with the commands computed from it. Rows go to
// the series as they are made (`output`: timeseries.csv in output.dir, written row by row, and/or
// the columns kept in memory); the summary's metrics are accumulated step by step.
#include <functional>

#include <nlohmann/json.hpp>

#include "farmsim/lib/scenario.h"
#include "plant/node/closed_loop_trim.h"
#include "plant/trim/steady_state.h"
#include "recorder/results/time_series.h"
#include "turbine_agent/control/baseline_controller.h"
#include "turbine_agent/control/turbine_controller.h"

namespace farm::sim {

struct RunResult {
  TimeSeries series;
  nlohmann::json summary;
  plant::SteadyState initial;
};

using ProgressCallback = std::function<void(long step, long total_steps)>;

// The results folder's file name of a single-turbine run's series.
inline constexpr const char* kSingleTurbineCsvName = "timeseries.csv";

// The CSV file is closed (complete) when it returns; std::runtime_error naming it if it cannot be
// written.
RunResult run_scenario(const Scenario& scenario, const SeriesOutput& output,
                       const ProgressCallback& progress = {});

}  // namespace farm::sim
