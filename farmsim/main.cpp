// farmsim: the command-line front end (run, import tools, trim).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <numbers>

#include "core/config/config_error.h"
#include "core/performance/performance_table.h"
#include "core/signals/signal.h"
#include "farmsim/lib/results.h"
#include "farmsim/lib/simulation.h"

namespace fs = std::filesystem;
using namespace farm;

namespace {

// A one-line progress bar on a terminal; silent otherwise (logs and CI stay clean).
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO)) {}
  void update(long step, long total) {
    if (!enabled_ || total <= 0) return;
    const int percent = static_cast<int>(100 * step / total);
    if (percent == last_percent_) return;
    last_percent_ = percent;
    const int width = 40, filled = width * percent / 100;
    std::fprintf(stderr, "\r[%.*s%*s] %3d%%", filled, "########################################",
                 width - filled, "", percent);
    if (step >= total) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  bool enabled_;
  int last_percent_ = -1;
};

int run_command(const fs::path& scenario_file, fs::path out_dir, bool plots, bool quiet) {
  const sim::Scenario scenario = sim::load_scenario(scenario_file);
  if (out_dir.empty()) out_dir = fs::path("results") / scenario.name;
  ProgressBar bar(!quiet);
  const auto t0 = std::chrono::steady_clock::now();
  const sim::RunResult result =
      sim::run_scenario(scenario, [&](long k, long n) { bar.update(k, n); });
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sim::write_results(out_dir, scenario, result, {plots, "inproc"});
  if (!quiet) {
    const auto& t = result.summary["turbines"][0];
    std::printf("%s: %.0f s simulated in %.2f s (%.0fx real time)\n", scenario.name.c_str(),
                scenario.duration_s, wall_s, scenario.duration_s / wall_s);
    std::printf("  mean power %.3f MW, energy %.4f MWh, max thrust %.1f kN, tower-base DEL %.0f kNm\n",
                t["mean_power_MW"].get<double>(), t["energy_MWh"].get<double>(),
                t["max_thrust_kN"].get<double>(), t["tower_base_DEL_kNm"].get<double>());
  }
  std::printf("results: %s\n", fs::absolute(out_dir).string().c_str());
  return 0;
}

int trim_command(const fs::path& scenario_file, const std::vector<double>& winds) {
  const sim::Scenario s = sim::load_scenario(scenario_file);
  control::BaselineController controller(s.controller, s.turbine, s.control_step_s);
  const plant::TurbineDynamics turbine(s.turbine);
  std::printf("%8s %10s %10s %10s %10s %10s %8s\n", "wind_m_s", "rotor_rpm", "pitch_deg", "power_kW",
              "thrust_kN", "tsr", "region");
  for (double v : winds) {
    const auto st = plant::trim(turbine, sim::baseline_operating_law(controller), v);
    std::printf("%8.2f %10.4f %10.4f %10.1f %10.1f %10.4f %8s\n", v,
                st.outputs.rotor_speed_rad_s * 30 / std::numbers::pi,
                st.outputs.pitch_rad * 180 / std::numbers::pi, st.outputs.electrical_power_w / 1e3,
                st.outputs.aero.thrust_n / 1e3, st.outputs.aero.tip_speed_ratio,
                st.pitching ? "pitch" : "torque");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"farmsim: wind-farm co-simulation with load-constrained turbine control"};
  app.require_subcommand(1);

  fs::path scenario_file, out_dir;
  bool no_plots = false, quiet = false;
  auto* run = app.add_subcommand("run", "run a scenario in-process and write its results folder");
  run->add_option("scenario", scenario_file, "scenario YAML")->required();
  run->add_option("--out", out_dir, "results folder (default results/<scenario name>)");
  run->add_flag("--no-plots", no_plots, "skip the PNG plots");
  run->add_flag("--quiet", quiet, "no progress bar and no summary lines");

  fs::path rosco_file, perf_out;
  std::string source_note;
  auto* imp = app.add_subcommand("import-rosco-performance",
                                 "convert a ROSCO Cp_Ct_Cq table to the project's CSV format");
  imp->add_option("file", rosco_file, "ROSCO Cp_Ct_Cq.*.txt")->required();
  imp->add_option("--out", perf_out, "output CSV (configs/turbines/NAME_performance.csv)")->required();
  imp->add_option("--source", source_note, "provenance note written into the header");

  fs::path sig_file, sig_out;
  std::string time_col = "time_s", value_col;
  auto* isig = app.add_subcommand("import-signal", "convert a time-series CSV into configs/signals/");
  isig->add_option("file", sig_file, "input CSV")->required();
  isig->add_option("--out", sig_out, "output CSV")->required();
  isig->add_option("--time-column", time_col, "time column name (default time_s)");
  isig->add_option("--column", value_col, "value column name")->required();
  isig->add_option("--source", source_note, "provenance note written into the header");

  std::vector<double> winds;
  auto* trim = app.add_subcommand("trim", "print the steady operating points of a scenario's turbine");
  trim->add_option("scenario", scenario_file, "scenario YAML")->required();
  trim->add_option("--wind-speed", winds, "wind speeds, m/s")->required();

  CLI11_PARSE(app, argc, argv);
  try {
    if (*run) return run_command(scenario_file, out_dir, !no_plots, quiet);
    if (*imp) {
      core::import_rosco_performance(rosco_file, perf_out,
                                     source_note.empty() ? rosco_file.string() : source_note);
      std::printf("wrote %s\n", perf_out.string().c_str());
      return 0;
    }
    if (*isig) {
      const auto series = core::read_csv_series(sig_file, time_col, value_col);
      std::vector<std::string> header = {
          "source: " + (source_note.empty() ? sig_file.string() : source_note),
          "converted by farmsim import-signal"};
      core::write_csv_series(sig_out, header, time_col, value_col, series);
      std::printf("wrote %s (%zu samples)\n", sig_out.string().c_str(), series.times_s.size());
      return 0;
    }
    if (*trim) return trim_command(scenario_file, winds);
  } catch (const core::ConfigError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return core::kConfigErrorExitCode;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
