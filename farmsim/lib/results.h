#pragma once
// The results folder of a run (README.md, "Results"):
//   manifest.json    scenario (name, file, text hash), version, seed, transport, output_hash,
//                    complete: true
//   timeseries.csv   one column per channel, units in the names
//   summary.json     metrics
//   *.png            plots (scripts/plot_results.py, Debian's matplotlib)
// The folder is written as DIR.partial and renamed to DIR only when everything is in it, so a
// folder named DIR always holds a whole results folder; a run that failed before recording
// leaves no DIR behind, and one that failed during a multi-process run says so in its manifest.
// `farmsim run` creates the staging folder before the run and streams the CSV files into it as
// the rows come (SeriesOutput::to_folder); the rest is written after the run.
#include <filesystem>
#include <string>
#include <vector>

#include "farmsim/lib/farm_simulation.h"
#include "farmsim/lib/output_folder.h"
#include "farmsim/lib/scenario.h"
#include "farmsim/lib/simulation.h"
#include "scenario/farm_scenario.h"

namespace farm::sim {

struct WriteOptions {
  WriteOptions(bool plots_ = true, std::string transport_ = "inproc")
      : plots(plots_), transport(std::move(transport_)) {}
  bool plots = true;
  std::string transport = "inproc";
  // Multi-process runs: every process with its role, turbine, vendor, pid and exit (null: this
  // process alone), the run id and domain, and whether the run completed. An incomplete run's
  // folder is still written (manifest "complete": false, with "failure" saying why), so that what
  // was recorded up to the failure is kept.
  nlohmann::json processes;
  nlohmann::json run;
  bool complete = true;
  std::string failure;
  // The manifest's run id: run["run_id"] over DDS, else this (--run-id), else
  // <scenario name>-<transport>-<pid>.
  std::string run_id;
};

// The folder write_results and write_farm_results make for out_dir (absolute, normalised).
std::filesystem::path results_folder_path(const std::filesystem::path& out_dir);

// Returns the final folder. A series whose CSV file is already the folder's (streamed there
// during the run) is left as it is; any other is written from its kept columns (std::logic_error
// if it kept none).
std::filesystem::path write_results(const std::filesystem::path& out_dir, const Scenario& scenario,
                                    const RunResult& result, const WriteOptions& options);
// The same into `folder`, the staging folder the run streamed its series into; commits it.
std::filesystem::path write_results(ResultsStaging& folder, const Scenario& scenario,
                                    const RunResult& result, const WriteOptions& options);

// A farm run's folder: manifest.json, farm.csv, turbine_NN.csv (the single-turbine channels),
// layout.csv, summary.json, and farm.png / layout.png.
std::filesystem::path write_farm_results(const std::filesystem::path& out_dir,
                                         const FarmScenario& scenario, const FarmRunResult& result,
                                         const WriteOptions& options);
std::filesystem::path write_farm_results(ResultsStaging& folder, const FarmScenario& scenario,
                                         const FarmRunResult& result, const WriteOptions& options);

// Path of the plotting script (FARM_PLOT_SCRIPT overrides the one in the source tree).
std::filesystem::path plot_script_path();
// Runs Debian's /usr/bin/python3 (it has matplotlib) on `script` with `args`, without a shell
// (a path passes as it is), the child with no signal blocked (ShutdownSignals blocks them in
// this process); true if it exited 0.
bool run_python_script(const std::filesystem::path& script, const std::vector<std::string>& args);
// A path under the project's data root (core::data_root(): FARM_DATA_ROOT from the environment,
// else the source tree compiled in), for defaults of the tools (configs); `relative` itself when
// the root is unknown.
std::filesystem::path data_path(const std::string& relative);

}  // namespace farm::sim
