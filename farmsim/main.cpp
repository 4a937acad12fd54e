// farmsim: the command-line front end (run, import tools, trim).
#include <spdlog/spdlog.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <numbers>

#include "core/config/config_error.h"
#include "core/performance/performance_table.h"
#include "core/signals/signal.h"
#include "farmsim/lib/cosim/launcher.h"
#include "farmsim/lib/deploy/deploy_cli.h"
#include "farmsim/lib/farm_simulation.h"
#include "farmsim/lib/identification.h"
#include "farmsim/lib/loop_identification.h"
#include "farmsim/lib/results.h"
#include "farmsim/lib/simulation.h"
#include "farmsim/lib/steady_farm.h"
#include "farmsim/lib/study_table2.h"
#include "farmsim/lib/study_thrust_margin.h"
#include "farmsim/lib/study_wake_models.h"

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

void print_farm_summary(const sim::FarmScenario& scenario, const nlohmann::json& summary,
                        double wall_s) {
  std::printf("%s: %zu turbines, %.0f s simulated in %.2f s (%.0fx real time)\n",
              scenario.name.c_str(), scenario.farm.turbines.size(), scenario.duration_s, wall_s,
              scenario.duration_s / wall_s);
  std::printf("  farm: mean power %.3f MW, energy %.4f MWh\n",
              summary["farm"]["mean_power_MW"].get<double>(),
              summary["farm"]["energy_MWh"].get<double>());
  std::printf("  %4s %10s %10s %12s %12s\n", "id", "wind m/s", "power MW", "max thrust kN",
              "mode switch");
  for (const auto& t : summary["turbines"]) {
    std::printf("  %4d %10.3f %10.3f %12.1f %12ld\n", t["id"].get<int>(),
                t["mean_wind_m_s"].get<double>(), t["mean_power_MW"].get<double>(),
                t["max_thrust_kN"].get<double>(),
                t["mode_switches"].is_null() ? -1L : t["mode_switches"].get<long>());
  }
  if (const auto& r = summary["rejected_samples"]; r["total"].get<long>() > 0) {
    std::printf(
        "  rejected samples: %ld (non-finite %ld, out of range %ld, unknown turbine %ld, "
        "past step %ld, duplicate %ld)\n",
        r["total"].get<long>(), r["non_finite"].get<long>(), r["out_of_range"].get<long>(),
        r["unknown_turbine"].get<long>(), r["past_step"].get<long>(), r["duplicate"].get<long>());
  }
}

int run_farm_command(const fs::path& scenario_file, fs::path out_dir, bool plots, bool quiet) {
  const sim::FarmScenario scenario = sim::load_farm_scenario(scenario_file);
  if (out_dir.empty()) out_dir = fs::path("results") / scenario.name;
  ProgressBar bar(!quiet);
  const auto t0 = std::chrono::steady_clock::now();
  const sim::FarmRunResult result =
      sim::run_farm_scenario(scenario, [&](long k, long n) { bar.update(k, n); });
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sim::write_farm_results(out_dir, scenario, result, {plots, "inproc"});
  if (!quiet) print_farm_summary(scenario, result.summary, wall_s);
  std::printf("results: %s\n", fs::absolute(out_dir).string().c_str());
  return 0;
}

// The multi-process run over DDS (launcher.h): services as child processes, recorder here.
int run_dds_command(const fs::path& scenario_file, fs::path out_dir, bool plots, bool quiet,
                    sim::LaunchOptions options) {
  // First, before any thread exists, so that every thread inherits the blocked mask.
  transport::lockstep::ShutdownSignals signals;
  const sim::FarmScenario scenario = sim::load_farm_scenario(scenario_file);
  if (options.settings.start_timeout <= std::chrono::nanoseconds::zero())
    options.settings.start_timeout = sim::default_start_timeout(scenario.farm.turbines.size());
  if (out_dir.empty()) out_dir = fs::path("results") / scenario.name;
  // The children log beside the results folder while the run goes on (results/x.logs for
  // results/x, and for results/x/ too), then the logs move into it: a failure that names a log
  // names it there.
  const fs::path folder_path = sim::results_folder_path(out_dir);
  const fs::path logs = folder_path.parent_path() / (folder_path.filename().string() + ".logs");
  fs::remove_all(logs);
  options.log_dir = logs;
  options.reported_log_dir = folder_path / "logs";
  if (options.service_dir.empty()) options.service_dir = sim::default_service_dir();
  ProgressBar bar(!quiet);
  const auto t0 = std::chrono::steady_clock::now();
  const sim::LaunchResult r = sim::launch_and_record(
      scenario, scenario_file, options, [&](long k, long n) { bar.update(k, n); }, &signals);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::json processes = nlohmann::json::array();
  processes.push_back({{"role", "recorder"},
                       {"transport", "dds"},
                       {"vendor", r.recorder_vendor},
                       {"pid", ::getpid()},
                       {"exit", nullptr}});
  // The DDS participant index (its UDP ports), when farmsim run fixed it; null: automatic.
  auto participant_index = [](int i) {
    return i == transport::kAutoParticipantIndex ? nlohmann::json(nullptr) : nlohmann::json(i);
  };
  processes.back()["participant_index"] = participant_index(r.recorder_participant_index);
  for (const auto& c : r.children) {
    nlohmann::json p = {{"role", std::string(transport::lockstep::role_name(c.role))},
                        {"transport", "dds"},
                        {"vendor", c.vendor},
                        {"pid", c.pid},
                        {"exit", c.exit},
                        {"peak_rss_kib", c.peak_rss_kib},
                        {"participant_index", participant_index(c.participant_index)}};
    if (c.role == transport::Role::kAgent) p["turbine"] = c.turbine_id;
    processes.push_back(p);
  }
  // Processes started elsewhere (--external) are known from their announcements.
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
  sim::WriteOptions w{plots, "dds"};
  w.processes = processes;
  w.run = {{"run_id", r.run_id},
           {"mode", options.settings.real_time ? "real_time" : "lock_step"},
           {"start_wall_ns", r.run.start_wall_ns},
           {"domain_id", r.domain_id},
           {"stop_acknowledged", r.stop_acknowledged},
           {"wall_time_s", wall_s},
           {"join_wall_s", r.run.join_wall_s},
           {"stepping_wall_s", r.run.stepping_wall_s},
           {"real_time_factor",
            r.run.stepping_wall_s > 0 ? scenario.duration_s / r.run.stepping_wall_s : 0.0}};
  w.complete = r.run.complete;
  w.failure = r.run.failure;
  const fs::path folder = sim::write_farm_results(out_dir, scenario, r.run.result, w);
  std::error_code ec;
  fs::remove_all(folder / "logs", ec);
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
  if (!quiet) {
    print_farm_summary(scenario, r.run.result.summary, wall_s);
    if (const auto rt = r.run.result.summary.find("real_time"); rt != r.run.result.summary.end()) {
      std::printf(
          "real time: %llu late inputs, %u safe-mode entries, %u hand-backs, %zu gap samples\n",
          static_cast<unsigned long long>((*rt)["late_inputs_total"].get<std::uint64_t>()),
          (*rt)["safe_mode_entries"].get<unsigned>(), (*rt)["retakes"].get<unsigned>(),
          (*rt)["gap_samples"].get<std::size_t>());
    }
    std::printf(
        "  over DDS (%s): %zu processes, start-up %.2f s, lock-step %.2f s (%.0fx real "
        "time)\n",
        options.vendor.c_str(), processes.size(), r.run.join_wall_s, r.run.stepping_wall_s,
        scenario.duration_s / r.run.stepping_wall_s);
  }
  std::printf("results: %s\n", fs::absolute(folder).string().c_str());
  return 0;
}

int steady_command(const fs::path& farm_file, const std::string& speeds, const std::string& dirs,
                   double ti, const std::string& model, const fs::path& out,
                   const fs::path& controller_dir) {
  const auto farm = core::load_farm_config(farm_file);
  std::vector<double> u, d;
  try {
    u = sim::parse_sweep(speeds);
    for (double x : sim::parse_sweep(dirs)) {
      if (x < 0 || x > 360)
        throw std::invalid_argument("direction " + std::to_string(x) + " outside [0, 360]");
      if (x < 360) d.push_back(x);
    }
  } catch (const std::invalid_argument& e) {
    throw core::ConfigError("command line", "--wind-speed/--direction", e.what());
  }
  if (!(ti >= 0 && ti <= 0.5))
    throw core::ConfigError("command line", "--ti", "expected a TI in [0, 0.5]");
  const auto rows = sim::evaluate_steady_farm(farm, u, d, ti, model, controller_dir);
  std::FILE* f = out.empty() ? stdout : std::fopen(out.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + out.string());
  const bool sweep = u.size() > 1 || d.size() > 1;
  std::fprintf(f, "%sid,x_m,y_m,wind_m_s,power_kW,ct,ti\n",
               sweep ? "wind_speed_m_s,direction_deg," : "");
  for (const auto& r : rows) {
    if (sweep) std::fprintf(f, "%.6g,%.6g,", r.wind_speed_m_s, r.direction_deg);
    std::fprintf(f, "%d,%.6g,%.6g,%.6f,%.3f,%.6f,%.5f\n", r.id, r.x_m, r.y_m, r.wind_m_s,
                 r.power_kW, r.ct, r.turbulence_intensity);
  }
  if (!out.empty()) {
    std::fclose(f);
    std::printf("wrote %s (%zu rows: %zu speeds x %zu directions x %zu turbines)\n", out.c_str(),
                rows.size(), u.size(), d.size(), farm.turbines.size());
  }
  return 0;
}

int run_command(const fs::path& scenario_file, fs::path out_dir, bool plots, bool quiet,
                const std::string& transport, const sim::LaunchOptions& launch) {
  if (launch.settings.real_time && transport == "inproc")
    throw core::ConfigError("command line", "--real-time",
                            "--transport dds: real time paces processes that can be lost; an "
                            "in-process run has none");
  if (sim::is_farm_scenario(scenario_file)) {
    if (transport == "inproc") return run_farm_command(scenario_file, out_dir, plots, quiet);
    return run_dds_command(scenario_file, out_dir, plots, quiet, launch);
  }
  if (transport == "dds")
    throw core::ConfigError(scenario_file.string(), "farm",
                            "a farm scenario for --transport dds (a single-turbine scenario runs "
                            "in-process; a farm of one turbine runs over DDS)");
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
    std::printf(
        "  mean power %.3f MW, energy %.4f MWh, max thrust %.1f kN, tower-base DEL %.0f kNm\n",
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
  std::printf("%8s %10s %10s %10s %10s %10s %8s\n", "wind_m_s", "rotor_rpm", "pitch_deg",
              "power_kW", "thrust_kN", "tsr", "region");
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

struct LoopGridOptions {
  double from_wind_m_s = 6.0;
  double to_wind_m_s = 13.0;
  int levels = 4;
  bool chirp = true;
  fs::path frf_csv;
};

struct GridMargins {
  control::SampledLoopMargins shipped;  // the smallest with the controller's gains
  control::SampledLoopMargins paper;    // the smallest with the paper's design
};

// The identified loop at every operating point of the grid, its fits and the thrust loop's
// margins with the controller's gains; the paper's design (K_P = 0, K_I from its first-order
// G(s), no feed-forward) is evaluated on the same responses, which do not depend on the thrust
// loop's gains (it is open while they are identified).
GridMargins print_loop_grid(const core::TurbineConfig& turbine,
                            const control::ControllerConfig& controller, const LoopGridOptions& o) {
  const sim::LoopIdentificationSetup setup;
  const control::TurbineController c(controller, turbine, setup.dt_s);
  const auto grid =
      sim::loop_operating_grid(turbine, controller, o.from_wind_m_s, o.to_wind_m_s, o.levels);
  std::printf("\nloop P_dem -> F_hat (down-regulator closed, thrust loop open), %zu points:\n",
              grid.size());
  std::printf("%6s %8s %8s %9s %6s %7s %7s %26s %7s | %7s %7s %8s %6s\n", "v m/s", "P_dem MW",
              "F kN", "kN/MW", "OS %", "R2 1st", "R2 2nd", "2nd+zero: Tz s, wn, zeta", "chirp",
              "GM dB", "PM deg", "wc rad/s", "Ms");
  std::FILE* csv = nullptr;
  if (!o.frf_csv.empty()) {
    csv = std::fopen(o.frf_csv.c_str(), "w");
    if (!csv) throw std::runtime_error("cannot write " + o.frf_csv.string());
    std::fprintf(
        csv,
        "wind_m_s,demanded_power_W,w_rad_s,thrust_est_mag_N_per_W,thrust_est_phase_deg,"
        "thrust_mag_N_per_W,thrust_phase_deg,tower_moment_mag_Nm_per_W,"
        "tower_moment_phase_deg,chirp_thrust_est_mag_N_per_W,chirp_thrust_est_phase_deg\n");
  }
  control::ControllerConfig paper = controller;
  paper.thrust.model = "paper";
  paper.thrust.feedforward = false;
  const auto paper_k =
      control::design_thrust_loop(controller.thrust.paper, controller.thrust.damping_ratio);
  GridMargins worst;
  for (auto* w : {&worst.shipped, &worst.paper}) {
    w->gain_margin_db = w->phase_margin_deg = std::numeric_limits<double>::infinity();
  }
  const auto keep_smallest = [](control::SampledLoopMargins& w,
                                const control::SampledLoopMargins& m) {
    w.gain_margin_db = std::min(w.gain_margin_db, m.gain_margin_db);
    w.phase_margin_deg = std::min(w.phase_margin_deg, m.phase_margin_deg);
    w.sensitivity_peak = std::max(w.sensitivity_peak, m.sensitivity_peak);
  };
  for (const auto& point : grid) {
    const auto r = sim::identify_loop(turbine, controller, point, setup, o.chirp);
    const auto [kp, ki] = c.thrust_gains(r.wind_estimate_m_s);
    const auto m = sim::thrust_loop_margins(turbine, controller, r, kp, ki, setup.dt_s);
    keep_smallest(worst.shipped, m);
    keep_smallest(worst.paper, sim::thrust_loop_margins(turbine, paper, r, paper_k.kp_w_per_n,
                                                        paper_k.ki_w_per_n_s, setup.dt_s));
    char chirp[16] = "-";
    if (o.chirp) std::snprintf(chirp, sizeof chirp, "%.1f%%", 100 * r.chirp_difference);
    std::printf(
        "%6.1f %8.2f %8.1f %9.1f %6.0f %7.3f %7.3f %10.2f %7.3f %7.2f %7s | %7.1f %7.1f %8.3f "
        "%6.2f\n",
        point.wind_m_s, point.demanded_power_w / 1e6, r.thrust_estimate_n / 1e3,
        r.second_order.gain * 1e3, 100 * r.step_overshoot, r.first_order.r_squared,
        r.second_order.r_squared, r.second_order.zero_s, r.second_order.natural_frequency_rad_s,
        r.second_order.damping_ratio, chirp, m.gain_margin_db, m.phase_margin_deg,
        m.crossover_rad_s, m.sensitivity_peak);
    if (csv) {
      const double deg = 180.0 / std::numbers::pi;
      for (std::size_t i = 0; i < r.w_rad_s.size(); ++i) {
        const auto ch = o.chirp ? r.chirp_thrust_estimate[i] : std::complex<double>(NAN, NAN);
        std::fprintf(csv, "%g,%g,%.6g,%.6g,%.4f,%.6g,%.4f,%.6g,%.4f,%.6g,%.4f\n", point.wind_m_s,
                     point.demanded_power_w, r.w_rad_s[i], std::abs(r.thrust_estimate[i]),
                     std::arg(r.thrust_estimate[i]) * deg, std::abs(r.thrust[i]),
                     std::arg(r.thrust[i]) * deg, std::abs(r.tower_moment[i]),
                     std::arg(r.tower_moment[i]) * deg, std::abs(ch), std::arg(ch) * deg);
      }
    }
  }
  if (csv) {
    std::fclose(csv);
    std::printf("  frequency responses written to %s\n", o.frf_csv.string().c_str());
  }
  std::printf(
      "  smallest margins with the %s gains: GM %.1f dB, PM %.1f deg, Ms %.2f (need GM >= 6 "
      "dB, PM >= 45 deg)\n",
      controller.thrust.model.c_str(), worst.shipped.gain_margin_db, worst.shipped.phase_margin_deg,
      worst.shipped.sensitivity_peak);
  std::printf(
      "  the paper's design (K_P = 0, K_I = %.4f W/(N s), no feed-forward) on this loop: "
      "GM %.1f dB, PM %.1f deg\n",
      paper_k.ki_w_per_n_s, worst.paper.gain_margin_db, worst.paper.phase_margin_deg);
  return worst;
}

// The paper's identification: a first-order G(s) = A/(s+B) fitted to one P_dem step.
void print_first_order_step(const core::TurbineConfig& turbine,
                            const control::ControllerConfig& controller,
                            const sim::IdentificationSetup& setup, const fs::path& csv) {
  const auto r = sim::identify_thrust_model(turbine, controller, setup);
  std::printf("identification: %s, %.1f m/s, P_dem step %.2f -> %.2f MW at t = %.1f s\n",
              turbine.name.c_str(), setup.wind_m_s, setup.power_from_w / 1e6,
              setup.power_to_w / 1e6, setup.step_time_s);
  std::printf("  thrust %.1f -> %.1f kN; first-order fit R^2 = %.5f (the paper's G(s) = A/(s+B))\n",
              r.initial_thrust_n / 1e3, r.final_thrust_n / 1e3, r.r_squared);
  std::printf("  fitted A = %.6g N/(W s)  B = %.6g 1/s  (DC gain %.1f kN/MW, tau %.2f s)\n",
              r.model.a_n_per_w_s, r.model.b_per_s, r.model.a_n_per_w_s / r.model.b_per_s * 1e3,
              1.0 / r.model.b_per_s);
  if (!csv.empty()) {
    std::FILE* f = std::fopen(csv.c_str(), "w");
    if (!f) throw std::runtime_error("cannot write " + csv.string());
    std::fprintf(f, "Time_s,PwrDem_kW,RotThrust_kN,ThrustEst_kN,ModelThrust_kN\n");
    for (std::size_t k = 0; k < r.time_s.size(); ++k) {
      std::fprintf(f, "%.3f,%.6g,%.8g,%.8g,%.8g\n", r.time_s[k], r.demanded_power_w[k] / 1e3,
                   r.true_thrust_n[k] / 1e3, r.estimated_thrust_n[k] / 1e3,
                   r.model_thrust_n[k] / 1e3);
    }
    std::fclose(f);
    std::printf("  response written to %s\n", csv.string().c_str());
  }
}

int identify_command(const fs::path& turbine_file, const fs::path& controller_file,
                     const sim::IdentificationSetup& setup, const fs::path& csv,
                     const LoopGridOptions& grid) {
  const auto turbine = core::load_turbine_config(turbine_file);
  const auto controller = control::load_controller_config(controller_file, turbine);
  try {
    print_first_order_step(turbine, controller, setup, csv);
  } catch (const std::runtime_error& e) {
    // The paper's step (3 -> 4 MW at 9 m/s by default) needs both powers below what the wind
    // gives; a smaller turbine has the grid below all the same.
    std::printf("first-order step identification skipped: %s\n", e.what());
  }
  const auto worst = print_loop_grid(turbine, controller, grid);
  return worst.shipped.gain_margin_db >= 6.0 && worst.shipped.phase_margin_deg >= 45.0 ? 0 : 3;
}

int table2_command(bool turbulent, const fs::path& out_dir, bool plots) {
  const fs::path scenario_file =
      sim::data_path("configs/scenarios") /
      (turbulent ? "paper_turbulent_9ms.yaml" : "paper_uniform_9ms.yaml");
  const sim::Scenario s = sim::load_scenario(scenario_file);
  const auto rows = sim::run_table2(s, {500e3, 475e3, 450e3, 425e3}, out_dir, plots);
  std::printf("Table II (%s): this plant | paper (SOWFA, max thrust about 512 kN unconstrained)\n",
              s.name.c_str());
  std::printf(
      "dF %% = (F_max,unconstrained - F_max) / F_max,unconstrained (ours); paper's dF %% = "
      "(F_max,unconstrained - F_ref) / F_max,unconstrained\n");
  std::printf("%8s %10s %9s %11s %11s %9s | %9s %11s %9s\n", "F_ref", "F_max", "dF %",
              "paper's dF%", "dP_max MW", "dP %", "dF %", "dP_max MW", "dP %");
  for (const auto& r : rows) {
    const sim::PaperTable2Row* p = nullptr;
    for (const auto& q : sim::paper_table2())
      if (q.thrust_ref_kN == r.thrust_ref_kN) p = &q;
    if (std::isnan(r.thrust_ref_kN)) {
      std::printf("%8s %10.1f %9s %11s %11s %9s |\n", "none", r.max_thrust_kN, "-", "-", "-", "-");
    } else {
      std::printf("%8.0f %10.1f %9.2f %11.2f %11.4f %9.2f | %9.2f %11.4f %9.1f\n", r.thrust_ref_kN,
                  r.max_thrust_kN, r.thrust_reduction_pct, r.paper_thrust_reduction_pct,
                  r.max_power_loss_MW, r.power_reduction_pct, p->thrust_reduction_pct,
                  p->max_power_loss_MW, p->power_reduction_pct);
    }
  }
  std::printf("results: %s\n", fs::absolute(out_dir / "table2.csv").string().c_str());
  return 0;
}

int thrust_margin_command(const fs::path& scenario_file, const std::vector<double>& margins,
                          const fs::path& out_dir, bool plots) {
  const sim::Scenario s = sim::load_scenario(scenario_file);
  std::vector<sim::ThrustMarginRow> rows;
  try {
    rows = sim::run_thrust_margin_study(s, margins, out_dir, plots);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return core::kConfigErrorExitCode;
  }
  std::printf("thrust margin study (%s): the loop tracks (1 - m) F_ref\n", s.name.c_str());
  std::printf("%8s %10s %12s %12s %10s %12s %12s\n", "m %", "peak/F_ref", "above F_ref s",
              "above 1.02 %", "DEL MN m", "energy MWh", "lost kWh");
  for (const auto& r : rows) {
    std::printf("%8.1f %10.4f %12.1f %12.2f %10.2f %12.4f %12.1f\n", 100 * r.margin, r.peak_ratio,
                r.time_above_limit_s, 100 * r.fraction_above_2pct, r.tower_del_kNm / 1e3,
                r.energy_MWh, 1e3 * r.energy_lost_MWh);
  }
  std::printf("results: %s\n", fs::absolute(out_dir / "thrust_margin.csv").string().c_str());
  return 0;
}

int redistribution_command(const fs::path& scenario_file, const fs::path& out_dir, bool plots) {
  sim::FarmScenario s = sim::load_farm_scenario(scenario_file);
  if (!s.farm_controller) {
    throw core::ConfigError(scenario_file.string(), "farm_controller",
                            "missing: the redistribution study needs a farm controller");
  }
  fs::create_directories(out_dir);
  const fs::path csv = out_dir / "comparison.csv";
  std::FILE* f = std::fopen(csv.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + csv.string());
  std::fprintf(f,
               "case,demand_energy_MWh,energy_MWh,power_rmse_MW,max_abs_error_MW,"
               "redistributed_energy_MWh,pjm_composite\n");
  std::printf("%-26s %12s %12s %10s %12s %14s %6s\n", "case", "demand MWh", "energy MWh", "RMSE MW",
              "max err MW", "redistrib. MWh", "PJM");
  for (bool redistribute : {true, false}) {
    s.farm_controller->dispatch.redistribution = redistribute;
    const auto r = sim::run_farm_scenario(s);
    const std::string name = redistribute ? "with_redistribution" : "without_redistribution";
    sim::write_farm_results(out_dir / name, s, r, {plots, "inproc"});
    const auto& fm = r.summary["farm"];
    const double pjm = fm["pjm_score"].is_null() ? NAN : fm["pjm_score"]["composite"].get<double>();
    std::fprintf(f, "%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f\n", name.c_str(),
                 fm["demand_energy_MWh"].get<double>(),
                 fm["energy_MWh_after_transient"].get<double>(), fm["power_rmse_MW"].get<double>(),
                 fm["max_abs_error_MW"].get<double>(), fm["redistributed_energy_MWh"].get<double>(),
                 pjm);
    std::printf("%-26s %12.4f %12.4f %10.4f %12.4f %14.4f %6.3f\n", name.c_str(),
                fm["demand_energy_MWh"].get<double>(),
                fm["energy_MWh_after_transient"].get<double>(), fm["power_rmse_MW"].get<double>(),
                fm["max_abs_error_MW"].get<double>(), fm["redistributed_energy_MWh"].get<double>(),
                pjm);
  }
  std::fclose(f);
  std::printf("results: %s\n", fs::absolute(out_dir).string().c_str());
  return 0;
}

int tune_estimator_command(const fs::path& scenario_file, double wind, double w_n, double zeta) {
  const sim::Scenario s = sim::load_scenario(scenario_file);
  control::TurbineController c(s.controller, s.turbine, s.control_step_s);
  const plant::TurbineDynamics turbine(s.turbine);
  const auto st = plant::trim(
      turbine, sim::operating_law(c.regulator(), s.turbine.generator.rated_power_w), wind);
  const double kv = c.estimator().torque_sensitivity_n_m_per_m_s(wind, st.outputs.rotor_speed_rad_s,
                                                                 st.outputs.pitch_rad);
  const double j = s.turbine.drivetrain_inertia_kg_m2();
  std::printf(
      "I&I tuning at %.1f m/s (greedy): k_v = %.4g N m/(m/s), J = %.4g kg m^2, J/k_v = %.1f s\n",
      wind, kv, j, j / kv);
  std::printf("  for w = %.3f rad/s, zeta = %.2f: gamma_m_rad = %.4g, beta_m_rad_s = %.4g\n", w_n,
              zeta, 2 * zeta * w_n * j / kv, w_n * w_n * j / kv);
  const double g = s.controller.wind_estimator.gamma_m_rad,
               b = s.controller.wind_estimator.beta_m_rad_s;
  std::printf("  configured gamma = %g, beta = %g: w = %.3f rad/s, zeta = %.2f\n", g, b,
              std::sqrt(b * kv / j), g * kv / j / (2 * std::sqrt(b * kv / j)));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"farmsim: wind-farm co-simulation with load-constrained turbine control"};
  app.require_subcommand(1);

  fs::path scenario_file, out_dir;
  bool no_plots = false, quiet = false;
  auto* run = app.add_subcommand(
      "run",
      "run a scenario and write its results folder: a farm scenario runs as a multi-process "
      "co-simulation over DDS by default (plant, one agent per turbine, farm controller, "
      "recorder), or in one process with --transport inproc");
  run->add_option("scenario", scenario_file, "scenario YAML")->required();
  run->add_option("--out", out_dir, "results folder (default results/<scenario name>)");
  run->add_flag("--no-plots", no_plots, "skip the PNG plots");
  run->add_flag("--quiet", quiet, "no progress bar and no summary lines");
  std::string transport_choice;
  sim::LaunchOptions launch;
  double start_timeout_s = 0, step_timeout_s = 30;  // 0: sim::default_start_timeout
  int domain_id = -1;
  std::vector<std::string> external;
  run->add_option("--transport", transport_choice,
                  "inproc | dds (default: dds for farm scenarios, inproc for single-turbine ones)")
      ->check(CLI::IsMember({"inproc", "dds"}));
  run->add_option("--dds", launch.vendor,
                  "DDS vendor of every process: cyclone | fast | mixed (alternating)")
      ->check(CLI::IsMember({"cyclone", "fast", "mixed"}))
      ->capture_default_str();
  for (auto [flag, target] : {std::pair{"--dds-plant", &launch.plant_vendor},
                              {"--dds-agents", &launch.agents_vendor},
                              {"--dds-farm-controller", &launch.farm_controller_vendor},
                              {"--dds-recorder", &launch.recorder_vendor}}) {
    run->add_option_function<std::string>(
           flag, [target](const std::string& v) { *target = v; },
           "vendor of this role's processes (overrides --dds): cyclone | fast")
        ->check(CLI::IsMember({"cyclone", "fast"}));
  }
  run->add_option("--domain", domain_id, "DDS domain id (default: a free one, leased for the run)")
      ->check(CLI::Range(0, transport::kMaxDomainId));
  run->add_option("--run-id", launch.run_id, "run id (default: scenario name and pid)");
  std::string network = "loopback";
  run->add_option("--network", network,
                  "DDS discovery of every process: loopback (this host only), peers, multicast")
      ->check(CLI::IsMember({"loopback", "peers", "multicast"}))
      ->capture_default_str();
  run->add_option("--peers", launch.peers,
                  "hosts to discover with --network peers (IPv4 or names), comma separated")
      ->delimiter(',');
  run->add_option("--observers", launch.settings.observers,
                  "extra TurbineStatus subscribers to wait for before the start")
      ->check(CLI::Range(0, 64));
  run->add_option("--external", external,
                  "participants not started here (started elsewhere): plant, farm_controller, "
                  "agents, agent:N")
      ->delimiter(',');
  std::vector<std::string> crash_agents;
  run->add_option("--inject-agent-crash", crash_agents,
                  "fault injection: TURBINE:STEP, that agent kills itself (SIGKILL) at that "
                  "step; TURBINE:leave, it aborts (SIGABRT) when it leaves a completed run")
      ->group("Fault injection")
      ->delimiter(',');
  run->add_option("--start-timeout-s", start_timeout_s,
                  "how long to wait for every participant at the start (default 120, and 4 s "
                  "per turbine for farms of more than 30: discovery grows with the farm)")
      ->check(CLI::PositiveNumber);
  run->add_option("--step-timeout-s", step_timeout_s,
                  "how long a step may wait for a participant before the run fails (default 30; "
                  "real time: how long without a sign of the plant)")
      ->check(CLI::PositiveNumber);
  run->add_flag("--real-time", launch.settings.real_time,
                "real-time mode (DDS only): steps paced to the wall clock, late inputs held and "
                "counted, lost agents and farm controller survived (scenario `real_time:` block)");

  fs::path rosco_file, perf_out;
  std::string source_note;
  auto* imp = app.add_subcommand("import-rosco-performance",
                                 "convert a ROSCO Cp_Ct_Cq table to the project's CSV format");
  imp->add_option("file", rosco_file, "ROSCO Cp_Ct_Cq.*.txt")->required();
  imp->add_option("--out", perf_out, "output CSV (configs/turbines/NAME_performance.csv)")
      ->required();
  imp->add_option("--source", source_note, "provenance note written into the header");

  fs::path sig_file, sig_out;
  std::string time_col = "time_s", value_col;
  auto* isig =
      app.add_subcommand("import-signal", "convert a time-series CSV into configs/signals/");
  isig->add_option("file", sig_file, "input CSV")->required();
  isig->add_option("--out", sig_out, "output CSV")->required();
  isig->add_option("--time-column", time_col, "time column name (default time_s)");
  isig->add_option("--column", value_col, "value column name")->required();
  isig->add_option("--source", source_note, "provenance note written into the header");

  std::vector<double> winds;
  auto* trim =
      app.add_subcommand("trim", "print the steady operating points of a scenario's turbine");
  trim->add_option("scenario", scenario_file, "scenario YAML")->required();
  trim->add_option("--wind-speed", winds, "wind speeds, m/s")->required();

  fs::path id_turbine = sim::data_path("configs/turbines") / "dtu10mw.yaml",
           id_controller = sim::data_path("configs/controllers") / "dtu10mw.yaml", id_csv;
  LoopGridOptions id_grid;
  sim::IdentificationSetup id_setup;
  auto* ident = app.add_subcommand(
      "identify",
      "identify the thrust loop (frequency responses, fits, margins) at a grid of points");
  ident->add_option("--turbine", id_turbine, "turbine YAML (default DTU 10 MW)");
  ident->add_option("--controller", id_controller, "controller YAML (default DTU 10 MW)");
  ident->add_option("--wind-speed", id_setup.wind_m_s, "uniform wind, m/s (default 9)");
  ident->add_option("--from-w", id_setup.power_from_w,
                    "demanded power before the step, W (default 3e6)");
  ident->add_option("--to-w", id_setup.power_to_w,
                    "demanded power after the step, W (default 4e6)");
  ident->add_option("--csv", id_csv, "write the response and the fitted model to this CSV");
  ident->add_flag("--estimated", id_setup.use_estimated_thrust,
                  "fit the estimated thrust F_hat instead of the true thrust");
  ident->add_option("--from-wind", id_grid.from_wind_m_s, "grid: lowest wind, m/s (default 6)");
  ident->add_option("--to-wind", id_grid.to_wind_m_s, "grid: highest wind, m/s (default 13)");
  ident->add_option("--levels", id_grid.levels, "grid: demanded powers per wind (default 4)");
  ident->add_option("--frf-csv", id_grid.frf_csv, "write every frequency response to this CSV");
  bool id_no_chirp = false;
  ident->add_flag("--no-chirp", id_no_chirp, "skip the chirp cross-check (faster)");

  double tune_wind = 9.0, tune_wn = 0.39, tune_zeta = 0.78;
  auto* tune =
      app.add_subcommand("tune-estimator", "I&I gains for a target error dynamics at a wind speed");
  tune->add_option("scenario", scenario_file, "scenario YAML")->required();
  tune->add_option("--wind-speed", tune_wind, "m/s (default 9)");
  tune->add_option("--natural-frequency", tune_wn, "rad/s (default 0.39)");
  tune->add_option("--damping", tune_zeta, "(default 0.78)");

  auto* study = app.add_subcommand("study", "parameter studies");
  study->require_subcommand(1);
  bool turbulent = false;
  fs::path study_out;
  auto* table2 = study->add_subcommand("table2", "the seed paper's Table II on this plant");
  table2->add_flag("--turbulent", turbulent,
                   "use paper_turbulent_9ms (TI 5 %) instead of uniform 9 m/s");
  table2->add_option("--out", study_out, "output folder")->required();
  table2->add_flag("--no-plots", no_plots, "skip the PNG plots");
  fs::path margin_scenario;
  std::vector<double> margins{0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.07, 0.10};
  auto* margin_study = study->add_subcommand(
      "thrust-margin", "a single-turbine scenario for each thrust margin below its limit");
  margin_study->add_option("scenario", margin_scenario, "scenario YAML (with a thrust limit)")
      ->required();
  margin_study->add_option("--out", study_out, "output folder")->required();
  margin_study
      ->add_option("--margins", margins,
                   "fractions of the limit (default 0 0.01 0.02 0.03 0.04 0.05 0.07 0.1)")
      ->delimiter(',');
  margin_study->add_flag("--no-plots", no_plots, "skip the PNG plot");
  fs::path wm_farm;
  sim::WakeModelStudyOptions wm;
  auto* wake_models = study->add_subcommand(
      "wake-models", "row power along a farm's main direction for every wake model and grid");
  wake_models->add_option("farm", wm_farm, "farm YAML (ours or FLORIS input)")->required();
  wake_models->add_option("--out", study_out, "output folder")->required();
  wake_models->add_option("--sigma", wm.sigma_deg,
                          "direction uncertainty, standard deviation in deg (default 5; 0: none)");
  wake_models->add_option("--direction", wm.direction_deg,
                          "main direction, deg (default: the farm's)");
  wake_models->add_option("--direction-step", wm.direction_step_deg, "deg (default 1)");
  wake_models->add_option("--wind-speed", wm.wind_speed_m_s, "m/s (default: the farm's)");
  wake_models->add_option("--ti", wm.turbulence_intensity, "ambient TI (default: the farm's)");
  wake_models->add_flag("--no-plots", no_plots, "skip the PNG plot");

  fs::path steady_farm, steady_out;
  std::string steady_speeds, steady_dirs, steady_model;
  double steady_ti = 0.06;
  auto* steady =
      app.add_subcommand("steady", "steady wake-model evaluation of a farm (wind-rose sweeps)");
  steady->add_option("farm", steady_farm, "farm YAML (ours or FLORIS input)")->required();
  steady->add_option("--wind-speed", steady_speeds, "m/s, or start:stop:step")->required();
  steady->add_option("--direction", steady_dirs, "deg (270 = from west), or start:stop:step")
      ->required();
  steady->add_option("--ti", steady_ti, "ambient turbulence intensity (default 0.06)");
  steady
      ->add_option("--model", steady_model,
                   "gauss | jensen | empirical_gauss (default: the farm file's)")
      ->check(CLI::IsMember({"gauss", "jensen", "empirical_gauss"}));
  steady->add_option("--out", steady_out, "CSV file (default: standard output)");
  fs::path steady_controllers;
  steady->add_option("--controllers", steady_controllers,
                     "folder of controller YAMLs by type name, for types without a power/thrust "
                     "table (default: <farm folder>/../controllers)");

  fs::path redis_scenario;
  auto* redis = study->add_subcommand(
      "redistribution", "a farm scenario run with and without redistribution, compared");
  redis->add_option("scenario", redis_scenario, "farm scenario with a farm_controller block")
      ->required();
  redis->add_option("--out", study_out, "output folder")->required();
  redis->add_flag("--no-plots", no_plots, "skip the PNG plots");

  sim::deploy::DeployCli deploy_cli(app);
  CLI11_PARSE(app, argc, argv);
  try {
    if (*run) {
      if (domain_id >= 0) launch.domain_id = domain_id;
      launch.network = transport::parse_network(network);
      if (launch.network == transport::Network::kPeers && launch.peers.empty())
        throw core::ConfigError("command line", "--peers", "a list of hosts for --network peers");
      for (const auto& e : external) {
        if (e != "plant" && e != "farm_controller" && e != "agents" && e.rfind("agent:", 0) != 0)
          throw core::ConfigError("command line", "--external",
                                  "plant, farm_controller, agents or agent:N, got '" + e + "'");
        launch.external.insert(e);
      }
      for (const auto& c : crash_agents) {
        const auto colon = c.find(':');
        try {
          if (colon == std::string::npos) throw std::invalid_argument(c);
          const auto turbine = static_cast<std::uint16_t>(std::stoi(c.substr(0, colon)));
          const std::string when = c.substr(colon + 1);
          if (when == "leave")
            launch.agent_abort_when_leaving.insert(turbine);
          else
            launch.agent_crash_at_step[turbine] = std::stol(when);
        } catch (const std::exception&) {
          throw core::ConfigError("command line", "--inject-agent-crash",
                                  "TURBINE:STEP or TURBINE:leave, got '" + c + "'");
        }
      }
      launch.settings.start_timeout =
          std::chrono::nanoseconds(static_cast<long long>(start_timeout_s * 1e9));  // 0: auto
      launch.settings.step_timeout =
          std::chrono::nanoseconds(static_cast<long long>(step_timeout_s * 1e9));
      return run_command(scenario_file, out_dir, !no_plots, quiet, transport_choice, launch);
    }
    if (*imp) {
      core::import_rosco_performance(rosco_file, perf_out, source_note);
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
    if (*ident) {
      id_grid.chirp = !id_no_chirp;
      return identify_command(id_turbine, id_controller, id_setup, id_csv, id_grid);
    }
    if (*steady)
      return steady_command(steady_farm, steady_speeds, steady_dirs, steady_ti, steady_model,
                            steady_out, steady_controllers);
    if (*redis) return redistribution_command(redis_scenario, study_out, !no_plots);
    if (*table2) return table2_command(turbulent, study_out, !no_plots);
    if (*margin_study) return thrust_margin_command(margin_scenario, margins, study_out, !no_plots);
    if (*wake_models) return sim::wake_models_command(wm_farm, study_out, wm, !no_plots);
    if (*tune) return tune_estimator_command(scenario_file, tune_wind, tune_wn, tune_zeta);
    if (deploy_cli.parsed()) return deploy_cli.run();
  } catch (const core::ConfigError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return core::kConfigErrorExitCode;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
