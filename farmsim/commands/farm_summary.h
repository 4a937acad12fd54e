#pragma once
// The summary table a farm run prints: the farm's power and energy, then a line per turbine and
// the rejected samples by cause.
#include <nlohmann/json.hpp>

#include "scenario/farm_scenario.h"

namespace farm::cli {

void print_farm_summary(const sim::FarmScenario& scenario, const nlohmann::json& summary,
                        double wall_s);

}  // namespace farm::cli
