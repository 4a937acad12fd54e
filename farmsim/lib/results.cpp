#include "farmsim/lib/results.h"

#include <spdlog/spdlog.h>
#include <xxhash.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>

#include "core/signals/signal.h"
#include "farmsim/lib/output_folder.h"

#ifndef FARM_VERSION
#define FARM_VERSION "unknown"
#endif

namespace farm::sim {

namespace fs = std::filesystem;

fs::path plot_script_path() {
  if (const char* env = std::getenv("FARM_PLOT_SCRIPT")) return env;
#ifdef FARM_SOURCE_DIR
  return fs::path(FARM_SOURCE_DIR) / "scripts" / "plot_results.py";
#else
  return "scripts/plot_results.py";
#endif
}

bool run_python_script(const fs::path& script, const std::vector<std::string>& args) {
  std::string python = "/usr/bin/python3";
  std::string script_s = script.string();
  std::vector<std::string> copy = args;
  std::vector<char*> argv = {python.data(), script_s.data()};
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t child = ::fork();
  if (child < 0) return false;
  if (child == 0) {
    sigset_t none;
    ::sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(child, &status, 0) < 0)
    if (errno != EINTR) return false;
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

fs::path data_path(const std::string& relative) {
  const fs::path root = core::data_root();
  return root.empty() ? fs::path(relative) : root / relative;
}

fs::path results_folder_path(const fs::path& out_dir) {
  fs::path p = fs::absolute(out_dir).lexically_normal();
  if (!p.has_filename()) p = p.parent_path();  // a trailing slash
  return p;
}

namespace {
void write_json(const fs::path& file, const nlohmann::json& j) {
  std::ofstream out(file);
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

bool make_plots(const fs::path& dir, const fs::path& script = plot_script_path()) {
  if (!fs::exists(script)) {
    spdlog::warn("plots skipped: {} not found", script.string());
    return false;
  }
  if (!run_python_script(script, {dir.string()})) {
    spdlog::warn("plots failed: /usr/bin/python3 {} {}", script.string(), dir.string());
    return false;
  }
  return true;
}
// `series` as `file`: already there when the run streamed it into the staging folder.
void place_csv(const TimeSeries& series, const fs::path& file) {
  if (!series.csv_file().empty() && fs::equivalent(series.csv_file(), file)) return;
  series.write_csv(file);
}
// The run id recorded in the manifest: the DDS run's own, or one for this in-process run.
std::string run_id_of(const WriteOptions& options, const std::string& scenario_name) {
  if (options.run.is_object() && options.run.contains("run_id") &&
      options.run["run_id"].is_string())
    return options.run["run_id"].get<std::string>();
  if (!options.run_id.empty()) return options.run_id;
  return scenario_name + "-" + options.transport + "-" + std::to_string(::getpid());
}
}  // namespace

fs::path write_results(const fs::path& out_dir, const Scenario& s, const RunResult& r,
                       const WriteOptions& options) {
  ResultsStaging folder(out_dir);
  return write_results(folder, s, r, options);
}

fs::path write_results(ResultsStaging& folder, const Scenario& s, const RunResult& r,
                       const WriteOptions& options) {
  const fs::path& partial = folder.dir();

  place_csv(r.series, partial / kSingleTurbineCsvName);
  write_json(partial / "summary.json", r.summary);
  nlohmann::json m;
  m["scenario"] = {{"name", s.name},
                   {"file", fs::absolute(s.file).string()},
                   {"xxh3_64", hex64(XXH3_64bits(s.text.data(), s.text.size()))},
                   {"text", s.text}};
  m["version"] = FARM_VERSION;
  m["seed"] = s.seed;
  m["transport"] = options.transport;
  m["processes"] = nlohmann::json::array(
      {{{"role", "farmsim"}, {"transport", options.transport}, {"vendor", nullptr}}});
  m["control_step_s"] = s.control_step_s;
  m["steps"] = s.steps;
  m["channels"] = r.series.names();
  m["output_hash"] = hex64(r.series.hash());
  m["complete"] = true;
  write_json(partial / "manifest.json", m);
  if (options.plots) make_plots(partial);
  return folder.commit(m, run_id_of(options, s.name));
}

fs::path write_farm_results(const fs::path& out_dir, const FarmScenario& s, const FarmRunResult& r,
                            const WriteOptions& options) {
  ResultsStaging folder(out_dir);
  return write_farm_results(folder, s, r, options);
}

fs::path write_farm_results(ResultsStaging& folder, const FarmScenario& s, const FarmRunResult& r,
                            const WriteOptions& options) {
  const fs::path& partial = folder.dir();
  place_csv(r.farm, partial / kFarmCsvName);
  for (std::size_t i = 0; i < r.turbines.size(); ++i)
    place_csv(r.turbines[i], partial / turbine_csv_name(s.farm.turbines[i].id));
  {
    std::ofstream layout(partial / "layout.csv");
    layout << "id,type,x_m,y_m,rotor_diameter_m,hub_height_m\n";
    for (const auto& t : s.farm.turbines) {
      layout << t.id << "," << t.type->name << "," << t.x_m << "," << t.y_m << ","
             << t.type->rotor_diameter_m << "," << t.type->hub_height_m << "\n";
    }
  }
  if (!r.wake_field.empty()) {
    std::ofstream field(partial / "wake_field.csv");
    field << "x_m,y_m,wind_m_s\n";
    for (const auto& p : r.wake_field) field << p[0] << "," << p[1] << "," << p[2] << "\n";
  }
  write_json(partial / "summary.json", r.summary);
  nlohmann::json m;
  m["scenario"] = {{"name", s.name},
                   {"file", fs::absolute(s.file).string()},
                   {"xxh3_64", hex64(XXH3_64bits(s.text.data(), s.text.size()))},
                   {"text", s.text}};
  m["farm"] = {{"file", fs::absolute(s.farm.file).string()}, {"turbines", s.farm.turbines.size()}};
  m["version"] = FARM_VERSION;
  m["seed"] = s.seed;
  m["transport"] = options.transport;
  m["processes"] =
      options.processes.is_null()
          ? nlohmann::json::array(
                {{{"role", "farmsim"}, {"transport", options.transport}, {"vendor", nullptr}}})
          : options.processes;
  if (!options.run.is_null()) m["run"] = options.run;
  m["control_step_s"] = s.control_step_s;
  m["wake_step_s"] = s.wake_dynamics.wake_step_s;
  m["steps"] = s.steps;
  m["output_hash"] = hex64(r.hash());
  m["complete"] = options.complete;
  if (!options.complete) m["failure"] = options.failure;
  write_json(partial / "manifest.json", m);
  if (options.plots) make_plots(partial, plot_script_path().parent_path() / "plot_farm.py");
  return folder.commit(m, run_id_of(options, s.name));
}

}  // namespace farm::sim
