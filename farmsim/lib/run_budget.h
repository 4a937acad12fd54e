#pragma once
// What a run will cost, estimated before it starts, and the budget past which farmsim refuses
// to start it without --force.
//
//   rows     = steps / output_every + 1
//   output   = rows * channels * 16 B      (CSV text, about 16 characters a value)
// The budget (docs/configuration.md): at most kMaxRunSteps steps and kMaxOutputBytes of CSV. A
// shipped scenario uses well under a hundredth. Memory is not budgeted: `farmsim run` writes the
// rows to disk as they come and accumulates the metrics step by step, so what it holds does not
// grow with the duration (but for a dispatching farm controller's tracking metrics, 24 B a control
// step: 2.4 GB at the step budget).
#include <cstdint>
#include <string>

#include "farmsim/lib/scenario.h"
#include "scenario/farm_scenario.h"

namespace farm::sim {

inline constexpr double kMaxRunSteps = 1e8;
inline constexpr double kMaxOutputBytes = 4.0 * (1u << 30);

struct RunEstimate {
  double steps = 0;
  double rows = 0;
  double channels = 0;
  double output_bytes = 0;
};

RunEstimate estimate_run(const Scenario& s);
RunEstimate estimate_run(const FarmScenario& s);

// Throws core::ConfigError(scenario file, "duration_s", the figures and the budget) when the
// estimate is past the budget and not `force`.
void enforce_run_budget(const RunEstimate& e, const std::string& scenario_file, bool force);

}  // namespace farm::sim
