// `farmsim run` over DDS (farmsim/lib/cosim/launcher.h): the services as child processes, the
// recorder in this process, writing the series row by row into the results' staging folder; then
// the rest of the results folder with the process table and the run's facts.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "core/config/config_error.h"
#include "farmsim/commands/farm_summary.h"
#include "farmsim/commands/progress_bar.h"
#include "farmsim/commands/run_modes.h"
#include "farmsim/lib/output_folder.h"
#include "farmsim/lib/results.h"
#include "farmsim/lib/run_budget.h"

namespace fs = std::filesystem;

namespace farm::cli {
namespace {

bool has_turbine(const sim::FarmScenario& scenario, int id) {
  for (const auto& t : scenario.farm.turbines)
    if (t.id == id) return true;
  return false;
}

// The DDS participant index (its UDP ports), when farmsim run fixed it; null: automatic.
nlohmann::json participant_index_json(int i) {
  return i == transport::kAutoParticipantIndex ? nlohmann::json(nullptr) : nlohmann::json(i);
}

// Every process of the run: the recorder (this one), the children, and the participants that
// were started elsewhere (--external), known from their announcements.
nlohmann::json process_table(const sim::LaunchResult& r) {
  nlohmann::json processes = nlohmann::json::array();
  processes.push_back(
      {{"role", "recorder"},
       {"transport", "dds"},
       {"vendor", r.recorder_vendor},
       {"pid", ::getpid()},
       {"exit", nullptr},
       {"participant_index", participant_index_json(r.recorder_participant_index)}});
  for (const auto& c : r.children) {
    nlohmann::json p = {{"role", std::string(transport::lockstep::role_name(c.role))},
                        {"transport", "dds"},
                        {"vendor", c.vendor},
                        {"pid", c.pid},
                        {"exit", c.exit},
                        {"peak_rss_kib", c.peak_rss_kib},
                        {"participant_index", participant_index_json(c.participant_index)}};
    if (c.role == transport::Role::kAgent) p["turbine"] = c.turbine_id;
    processes.push_back(p);
  }
  for (const auto& a : r.run.processes) {
    bool ours = a.role == transport::Role::kRecorder;
    for (const auto& c : r.children)
      ours = ours || (c.role == a.role && c.turbine_id == a.turbine_id);
    if (ours) continue;
    nlohmann::json p = {{"role", std::string(transport::lockstep::role_name(a.role))},
                        {"transport", "dds"},
                        {"vendor", a.vendor},
                        {"pid", a.pid},
                        {"exit", nullptr},
                        {"external", true}};
    if (a.role == transport::Role::kAgent) p["turbine"] = a.turbine_id;
    processes.push_back(p);
  }
  return processes;
}

nlohmann::json run_facts(const sim::FarmScenario& scenario, const sim::LaunchOptions& options,
                         const sim::LaunchResult& r, double wall_s) {
  return {{"run_id", r.run_id},
          {"mode", options.settings.real_time ? "real_time" : "lock_step"},
          {"start_wall_ns", r.run.start_wall_ns},
          {"domain_id", r.domain_id},
          {"stop_acknowledged", r.stop_acknowledged},
          {"wall_time_s", wall_s},
          {"join_wall_s", r.run.join_wall_s},
          {"stepping_wall_s", r.run.stepping_wall_s},
          {"real_time_factor",
           r.run.stepping_wall_s > 0 ? scenario.duration_s / r.run.stepping_wall_s : 0.0}};
}

void print_dds_summary(const sim::FarmScenario& scenario, const sim::LaunchOptions& options,
                       const sim::LaunchResult& r, std::size_t process_count, double wall_s) {
  print_farm_summary(scenario, r.run.result.summary, wall_s);
  if (const auto rt = r.run.result.summary.find("real_time"); rt != r.run.result.summary.end()) {
    std::printf(
        "real time: %llu late inputs, %u safe-mode entries, %u hand-backs, %zu gap samples\n",
        static_cast<unsigned long long>((*rt)["late_inputs_total"].get<std::uint64_t>()),
        (*rt)["safe_mode_entries"].get<unsigned>(), (*rt)["retakes"].get<unsigned>(),
        (*rt)["gap_samples"].get<std::size_t>());
  }
  std::printf(
      "  over DDS (%s): %zu processes, start-up %.2f s, lock-step %.2f s (%.0fx real time)\n",
      options.vendor.c_str(), process_count, r.run.join_wall_s, r.run.stepping_wall_s,
      scenario.duration_s / r.run.stepping_wall_s);
}

}  // namespace

int run_farm_over_dds(const fs::path& scenario_file, const RunOutput& output,
                      sim::LaunchOptions options) {
  // First, before any thread exists, so that every thread inherits the blocked mask.
  transport::lockstep::ShutdownSignals signals;
  const sim::FarmScenario scenario = sim::load_farm_scenario(scenario_file);
  for (const auto& [turbine, step] : options.agent_crash_at_step) {
    if (!has_turbine(scenario, turbine))
      throw core::ConfigError("command line", "--inject-agent-crash",
                              "a turbine of the farm, got turbine " + std::to_string(turbine));
    if (step < 0 || step > scenario.steps)
      throw core::ConfigError(
          "command line", "--inject-agent-crash",
          "a step in [0, " + std::to_string(scenario.steps) + "], got " + std::to_string(step));
  }
  for (const auto turbine : options.agent_abort_when_leaving)
    if (!has_turbine(scenario, turbine))
      throw core::ConfigError("command line", "--inject-agent-crash",
                              "a turbine of the farm, got turbine " + std::to_string(turbine));
  if (options.settings.start_timeout <= std::chrono::nanoseconds::zero())
    options.settings.start_timeout = sim::default_start_timeout(scenario.farm.turbines.size());
  const fs::path out_dir =
      checked_results_folder(scenario.name, scenario_file, sim::estimate_run(scenario), output);
  // The children log beside the results folder while the run goes on, in a fresh folder of ours
  // (never a user's NAME.logs), then the logs move into it: a failure that names a log names it
  // there.
  const fs::path folder_path = sim::results_folder_path(out_dir);
  const fs::path logs =
      sim::make_unique_folder(folder_path.parent_path(), folder_path.filename().string() + ".logs");
  options.log_dir = logs;
  options.reported_log_dir = folder_path / "logs";
  if (options.service_dir.empty()) options.service_dir = sim::default_service_dir();
  sim::ResultsStaging staging(out_dir);
  options.series = sim::SeriesOutput::to_folder(staging.dir());
  ProgressBar bar(!output.quiet);
  const auto t0 = std::chrono::steady_clock::now();
  const sim::LaunchResult r = sim::launch_and_record(
      scenario, scenario_file, options, [&](long k, long n) { bar.update(k, n); }, &signals);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  sim::WriteOptions w{output.plots, "dds"};
  w.processes = process_table(r);
  w.run = run_facts(scenario, options, r, wall_s);
  w.complete = r.run.complete;
  w.failure = r.run.failure;
  const fs::path folder = sim::write_farm_results(staging, scenario, r.run.result, w);
  std::error_code ec;
  fs::rename(logs, folder / "logs", ec);
  if (ec)
    spdlog::warn("farmsim: the services' logs stay in {} (cannot move them into {}: {})",
                 logs.string(), (folder / "logs").string(), ec.message());
  if (!r.run.complete) {
    std::fprintf(stderr, "error: the run failed: %s\nincomplete results: %s\n", w.failure.c_str(),
                 fs::absolute(folder).string().c_str());
    return r.run.reason == transport::StopReason::kInterrupted ? 130 : 1;
  }
  // The results are complete (the recorder had every sample before the Stop), but a service that
  // ended otherwise than by exit 0 is worth a look: e.g. Debian's Fast DDS 2.9.1 can abort one
  // while many participants leave (transport/detail/qos.h, kLockStepParticipantLease).
  const fs::path logs_now = fs::absolute(ec ? logs : folder / "logs");
  for (const auto& c : r.children)
    if (!c.exit.empty() && c.exit != "exit 0")
      spdlog::warn("farmsim: the run is complete, but {} (pid {}) ended with {}; its log: {}",
                   c.name, c.pid, c.exit, (logs_now / c.log.filename()).string());
  if (!output.quiet) print_dds_summary(scenario, options, r, w.processes.size(), wall_s);
  std::printf("results: %s\n", fs::absolute(folder).string().c_str());
  return 0;
}

}  // namespace farm::cli
