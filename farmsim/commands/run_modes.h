#pragma once
// The three ways `farmsim run` runs a scenario; each writes the results folder and prints the
// summary, and returns the exit code.
#include <filesystem>

#include "farmsim/lib/cosim/launcher.h"

namespace farm::cli {

struct RunOutput {
  std::filesystem::path out_dir;  // empty: results/<scenario name>
  bool plots = true;
  bool quiet = false;
  bool force = false;  // past the run budget (farmsim/lib/run_budget.h)
};

// A single-turbine scenario, in this process.
int run_single_turbine(const std::filesystem::path& scenario_file, const RunOutput& output);
// A farm scenario, every role in this process.
int run_farm_in_process(const std::filesystem::path& scenario_file, const RunOutput& output);
// A farm scenario as a multi-process co-simulation over DDS; the recorder runs in this process.
int run_farm_over_dds(const std::filesystem::path& scenario_file, const RunOutput& output,
                      sim::LaunchOptions options);

}  // namespace farm::cli
