// `farmsim run` in one process: a single-turbine scenario, or a farm with every role here. The
// results' staging folder is made before the run and the series are written into it row by row.
#include <chrono>
#include <cstdio>

#include "farmsim/commands/farm_summary.h"
#include "farmsim/commands/progress_bar.h"
#include "farmsim/commands/run_modes.h"
#include "farmsim/lib/farm_simulation.h"
#include "farmsim/lib/output_folder.h"
#include "farmsim/lib/results.h"
#include "farmsim/lib/run_budget.h"
#include "farmsim/lib/simulation.h"

namespace fs = std::filesystem;

namespace farm::cli {
namespace {

// Runs `run(progress)` with a progress bar on a terminal; `wall_s` is its wall time.
template <class Run>
auto timed_run(bool quiet, double& wall_s, Run run) {
  ProgressBar bar(!quiet);
  const auto t0 = std::chrono::steady_clock::now();
  auto result = run([&](long k, long n) { bar.update(k, n); });
  wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

sim::WriteOptions in_process_write_options(const RunOutput& output) {
  sim::WriteOptions w{output.plots, "inproc"};
  w.run_id = output.run_id;
  return w;
}

}  // namespace

fs::path checked_results_folder(const std::string& scenario_name, const fs::path& scenario_file,
                                const sim::RunEstimate& estimate, const RunOutput& output) {
  sim::enforce_run_budget(estimate, scenario_file.string(), output.force);
  const fs::path out_dir = output.out_dir.empty()
                               ? fs::path("results") / sim::safe_path_component(scenario_name)
                               : output.out_dir;
  sim::check_results_destination(out_dir);
  return out_dir;
}

int run_farm_in_process(const fs::path& scenario_file, const RunOutput& output) {
  const sim::FarmScenario scenario = sim::load_farm_scenario(scenario_file);
  const fs::path out_dir =
      checked_results_folder(scenario.name, scenario_file, sim::estimate_run(scenario), output);
  sim::ResultsStaging folder(out_dir);
  double wall_s = 0;
  const sim::FarmRunResult result = timed_run(output.quiet, wall_s, [&](auto progress) {
    return sim::run_farm_scenario(scenario, sim::SeriesOutput::to_folder(folder.dir()), progress);
  });
  sim::write_farm_results(folder, scenario, result, in_process_write_options(output));
  if (!output.quiet) print_farm_summary(scenario, result.summary, wall_s);
  std::printf("results: %s\n", fs::absolute(out_dir).string().c_str());
  return 0;
}

int run_single_turbine(const fs::path& scenario_file, const RunOutput& output) {
  const sim::Scenario scenario = sim::load_scenario(scenario_file);
  const fs::path out_dir =
      checked_results_folder(scenario.name, scenario_file, sim::estimate_run(scenario), output);
  sim::ResultsStaging folder(out_dir);
  double wall_s = 0;
  const sim::RunResult result = timed_run(output.quiet, wall_s, [&](auto progress) {
    return sim::run_scenario(scenario, sim::SeriesOutput::to_folder(folder.dir()), progress);
  });
  sim::write_results(folder, scenario, result, in_process_write_options(output));
  if (!output.quiet) {
    const auto& t = result.summary["turbines"][0];
    std::printf("%s: %.0f s simulated in %.2f s (%.0fx real time)\n", scenario.name.c_str(),
                scenario.duration_s, wall_s, scenario.duration_s / wall_s);
    std::printf(
        "  mean power %.3f MW, energy %.4f MWh, max thrust %.1f kN, tower-base DEL %.0f kNm\n",
        t["mean_power_MW"].get<double>(), t["energy_MWh"].get<double>(),
        t["max_thrust_kN"].get<double>(), t["tower_base_DEL_kNm"].get<double>());
  }
  std::printf("results: %s\n", fs::absolute(out_dir).string().c_str());
  return 0;
}

}  // namespace farm::cli
