#pragma once
// The three ways `farmsim run` runs a scenario; each writes the results folder and prints the
// summary, and returns the exit code.
#include <filesystem>

#include "farmsim/lib/cosim/launcher.h"
#include "farmsim/lib/run_budget.h"

namespace farm::cli {

struct RunOutput {
  std::filesystem::path out_dir;  // empty: results/<scenario name>
  bool plots = true;
  bool quiet = false;
  bool force = false;  // past the run budget (farmsim/lib/run_budget.h)
  std::string run_id;  // the manifest's run id (empty: one made for the run)
};

// The results folder of a run (--out, or results/<scenario name>), checked before the run starts
// together with the run's budget, so that no run is done for nothing.
std::filesystem::path checked_results_folder(const std::string& scenario_name,
                                             const std::filesystem::path& scenario_file,
                                             const sim::RunEstimate& estimate,
                                             const RunOutput& output);

// A single-turbine scenario, in this process.
int run_single_turbine(const std::filesystem::path& scenario_file, const RunOutput& output);
// A farm scenario, every role in this process.
int run_farm_in_process(const std::filesystem::path& scenario_file, const RunOutput& output);
// A farm scenario as a multi-process co-simulation over DDS; the recorder runs in this process.
int run_farm_over_dds(const std::filesystem::path& scenario_file, const RunOutput& output,
                      sim::LaunchOptions options);

}  // namespace farm::cli
