// `farmsim identify`: the thrust loop identified on the plant it closes. First the paper's
// first-order G(s) = A/(s+B) fitted to one P_dem step; then, at every point of a grid of wind
// speeds and demanded powers, the frequency response P_dem -> F_hat with the down-regulator closed
// and the thrust loop open, its fits, and the thrust loop's margins with the controller's gains and
// with the paper's design. With --design (or --write-schedule FILE) the gain schedule designed
// on those responses (sim::design_thrust_schedule), its margins at every point beside those of
// the configured gains, and the YAML block of the schedule. Exit 3 when the smallest margins (of
// the designed schedule with --design) are short of GM 6 dB or PM 45 deg.
#include <algorithm>
#include <complex>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/config/config_error.h"
#include "farmsim/commands/command.h"
#include "farmsim/commands/validators.h"
#include "farmsim/lib/identification.h"
#include "farmsim/lib/loop_identification.h"
#include "farmsim/lib/results.h"
#include "turbine_agent/control/turbine_controller.h"

namespace fs = std::filesystem;

namespace farm::cli {
namespace {

struct LoopGridOptions {
  double from_wind_m_s = 6.0;
  double to_wind_m_s = 13.0;
  int levels = 4;
  bool chirp = true;
  fs::path frf_csv;
  bool design = false;
  fs::path schedule_yaml;
  sim::ThrustGainDesignTargets targets;
};

struct GridMargins {
  control::SampledLoopMargins shipped;  // the smallest with the controller's gains
  control::SampledLoopMargins paper;    // the smallest with the paper's design
  std::vector<sim::LoopResponse> responses;
};

void keep_smallest(control::SampledLoopMargins& w, const control::SampledLoopMargins& m) {
  w.gain_margin_db = std::min(w.gain_margin_db, m.gain_margin_db);
  w.phase_margin_deg = std::min(w.phase_margin_deg, m.phase_margin_deg);
  w.sensitivity_peak = std::max(w.sensitivity_peak, m.sensitivity_peak);
}

control::SampledLoopMargins no_margins_yet() {
  control::SampledLoopMargins w;
  w.gain_margin_db = w.phase_margin_deg = std::numeric_limits<double>::infinity();
  return w;
}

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
  worst.shipped = worst.paper = no_margins_yet();
  for (const auto& point : grid) {
    worst.responses.push_back(sim::identify_loop(turbine, controller, point, setup, o.chirp));
    const auto& r = worst.responses.back();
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

// The schedule designed on the grid's responses (sim::design_thrust_schedule), the margins it
// gives at every point beside those of the controller's gains, and, with --write-schedule, the
// `thrust_control.schedule` block for the controller YAML with the margins as comments. Returns
// the smallest margins of the designed schedule over the grid.
control::SampledLoopMargins design_schedule(const core::TurbineConfig& turbine,
                                            const control::ControllerConfig& controller,
                                            const LoopGridOptions& o, const GridMargins& grid) {
  const sim::LoopIdentificationSetup setup;
  const auto& t = o.targets;
  const auto design =
      sim::design_thrust_schedule(turbine, controller, grid.responses, setup.dt_s, t);
  control::ControllerConfig designed = controller;
  designed.thrust.schedule_wind_m_s.clear();
  designed.thrust.schedule_kp_w_per_n.clear();
  designed.thrust.schedule_ki_w_per_n_s.clear();
  for (const auto& d : design) {
    designed.thrust.schedule_wind_m_s.push_back(d.wind_m_s);
    designed.thrust.schedule_kp_w_per_n.push_back(d.kp_w_per_n);
    designed.thrust.schedule_ki_w_per_n_s.push_back(d.ki_w_per_n_s);
  }
  const control::TurbineController before(controller, turbine, setup.dt_s);
  const control::TurbineController after(designed, turbine, setup.dt_s);
  std::printf(
      "\ndesigned schedule (at each wind the highest crossover with GM >= %.1f dB, PM >= %.1f "
      "deg, Ms <= %.2f, wc <= the pitch loop's w_n at its points):\n",
      t.gm_min_db + t.allowance_db, t.pm_min_deg + t.allowance_deg, t.max_sensitivity);
  std::printf("%6s %8s | %8s %8s %7s %7s | %8s %8s %7s %7s %8s\n", "v m/s", "P_dem MW", "K_P",
              "K_I", "GM dB", "PM deg", "K_P new", "K_I new", "GM dB", "PM deg", "wc rad/s");
  std::vector<control::SampledLoopMargins> per_wind(design.size(), no_margins_yet());
  control::SampledLoopMargins overall = no_margins_yet();
  for (const auto& r : grid.responses) {
    const auto [kp0, ki0] = before.thrust_gains(r.wind_estimate_m_s);
    const auto [kp1, ki1] = after.thrust_gains(r.wind_estimate_m_s);
    const auto m0 = sim::thrust_loop_margins(turbine, controller, r, kp0, ki0, setup.dt_s);
    const auto m1 = sim::thrust_loop_margins(turbine, designed, r, kp1, ki1, setup.dt_s);
    keep_smallest(overall, m1);
    for (std::size_t i = 0; i < design.size(); ++i) {
      if (design[i].wind_m_s == r.point.wind_m_s) keep_smallest(per_wind[i], m1);
    }
    std::printf("%6.1f %8.2f | %8.4g %8.4g %7.1f %7.1f | %8.4g %8.4g %7.1f %7.1f %8.3f\n",
                r.point.wind_m_s, r.point.demanded_power_w / 1e6, kp0, ki0, m0.gain_margin_db,
                m0.phase_margin_deg, kp1, ki1, m1.gain_margin_db, m1.phase_margin_deg,
                m1.crossover_rad_s);
  }
  std::printf("  smallest margins with the designed schedule: GM %.1f dB, PM %.1f deg, Ms %.2f\n",
              overall.gain_margin_db, overall.phase_margin_deg, overall.sensitivity_peak);
  if (!o.schedule_yaml.empty()) {
    std::FILE* f = std::fopen(o.schedule_yaml.c_str(), "w");
    if (!f) throw std::runtime_error("cannot write " + o.schedule_yaml.string());
    const auto list = [&](auto member, const char* fmt) {
      std::string s = "[";
      for (std::size_t i = 0; i < design.size(); ++i) {
        char b[32];
        std::snprintf(b, sizeof b, fmt, design[i].*member);
        s += (i ? ", " : "") + std::string(b);
      }
      return s + "]";
    };
    std::fprintf(
        f,
        "  # PI on top of the feed-forward, scheduled on the estimated wind. Designed by\n"
        "  # `farmsim identify --turbine %s --controller %s\n"
        "  #  --from-wind %g --to-wind %g --levels %d --write-schedule FILE`: at each wind\n"
        "  # the highest crossover with GM >= %.1f dB, PM >= %.1f deg, Ms <= %.2f and\n"
        "  # no crossover above the down-regulated pitch loop's w_n at its %d powers.\n"
        "  # Smallest margins over the grid with this schedule: GM %.1f dB, PM %.1f deg,\n"
        "  # Ms %.2f. Per wind (GM dB, PM deg, crossover rad/s):\n",
        turbine.file.filename().string().c_str(), controller.file.filename().string().c_str(),
        o.from_wind_m_s, o.to_wind_m_s, o.levels, t.gm_min_db + t.allowance_db,
        t.pm_min_deg + t.allowance_deg, t.max_sensitivity, o.levels, overall.gain_margin_db,
        overall.phase_margin_deg, overall.sensitivity_peak);
    for (std::size_t i = 0; i < design.size(); ++i) {
      std::fprintf(f, "  #   %4.1f m/s: %5.1f, %5.1f, %.3f\n", design[i].wind_m_s,
                   per_wind[i].gain_margin_db, per_wind[i].phase_margin_deg,
                   design[i].worst.crossover_rad_s);
    }
    std::fprintf(f, "  schedule:\n    wind_m_s: %s\n    kp_w_per_n: %s\n    ki_w_per_n_s: %s\n",
                 list(&sim::ThrustGainDesignPoint::wind_m_s, "%.1f").c_str(),
                 list(&sim::ThrustGainDesignPoint::kp_w_per_n, "%.4g").c_str(),
                 list(&sim::ThrustGainDesignPoint::ki_w_per_n_s, "%.4g").c_str());
    std::fclose(f);
    std::printf("  schedule written to %s\n", o.schedule_yaml.string().c_str());
  }
  return overall;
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

class IdentifyCommand final : public Command {
 public:
  explicit IdentifyCommand(CLI::App& parent)
      : Command(parent.add_subcommand("identify",
                                      "identify the thrust loop (frequency responses, fits, "
                                      "margins) at a grid of points")) {
    app_->add_option("--turbine", turbine_file_, "turbine YAML (default DTU 10 MW)");
    app_->add_option("--controller", controller_file_, "controller YAML (default DTU 10 MW)");
    app_->add_option("--wind-speed", setup_.wind_m_s, "uniform wind, m/s (default 9)")
        ->check(finite_in(0.0, 50.0, "m/s", true));
    app_->add_option("--from-w", setup_.power_from_w,
                     "demanded power before the step, W (default 3e6)")
        ->check(finite_in(0.0, 1e8, "W", true));
    app_->add_option("--to-w", setup_.power_to_w, "demanded power after the step, W (default 4e6)")
        ->check(finite_in(0.0, 1e8, "W", true));
    app_->add_option("--csv", csv_, "write the response and the fitted model to this CSV");
    app_->add_flag("--estimated", setup_.use_estimated_thrust,
                   "fit the estimated thrust F_hat instead of the true thrust");
    app_->add_option("--from-wind", grid_.from_wind_m_s, "grid: lowest wind, m/s (default 6)")
        ->check(finite_in(0.0, 50.0, "m/s", true));
    app_->add_option("--to-wind", grid_.to_wind_m_s, "grid: highest wind, m/s (default 13)")
        ->check(finite_in(0.0, 50.0, "m/s", true));
    app_->add_option("--levels", grid_.levels, "grid: demanded powers per wind (default 4)")
        ->check(CLI::Range(1, 20));
    app_->add_option("--frf-csv", grid_.frf_csv, "write every frequency response to this CSV");
    app_->add_flag("--no-chirp", no_chirp_, "skip the chirp cross-check (faster)");
    app_->add_flag("--design", grid_.design,
                   "design the thrust loop's gain schedule on the grid's responses; the exit "
                   "status then judges the designed schedule");
    app_->add_option("--write-schedule", grid_.schedule_yaml,
                     "with the design: write its thrust_control.schedule block (YAML) here");
    app_->add_option("--allowance-db", grid_.targets.allowance_db,
                     "design: gain margin beyond 6 dB at the design points (default 3)")
        ->check(finite_in(0.0, 40.0, "dB", false));
    app_->add_option("--allowance-deg", grid_.targets.allowance_deg,
                     "design: phase margin beyond 45 deg at the design points (default 5)")
        ->check(finite_in(0.0, 40.0, "deg", false));
    app_->add_option("--max-crossover", grid_.targets.max_crossover_rad_s,
                     "design: highest gain crossover, rad/s (default: the down-regulated pitch "
                     "loop's natural frequency)")
        ->check(finite_in(0.0, 100.0, "rad/s", true));
    app_->add_option("--max-sensitivity", grid_.targets.max_sensitivity,
                     "design: largest M_s at the design points (default 1.7)")
        ->check(finite_in(1.0, 10.0, "", true));
  }

  int run() override {
    if (!grid_.schedule_yaml.empty()) {
      grid_.design = true;
      // Before the identification, which takes minutes: the file must be writable.
      std::FILE* f = std::fopen(grid_.schedule_yaml.c_str(), "w");
      if (!f) {
        throw core::ConfigError("command line", "--write-schedule",
                                "expected a writable file, got " + grid_.schedule_yaml.string());
      }
      std::fclose(f);
    }
    grid_.chirp = !no_chirp_;
    if (grid_.from_wind_m_s > grid_.to_wind_m_s)
      throw core::ConfigError("command line", "--from-wind",
                              "expected at most --to-wind (" + std::to_string(grid_.to_wind_m_s) +
                                  " m/s), got " + std::to_string(grid_.from_wind_m_s) + " m/s");
    const auto turbine = core::load_turbine_config(turbine_file_);
    const auto controller = control::load_controller_config(controller_file_, turbine);
    try {
      print_first_order_step(turbine, controller, setup_, csv_);
    } catch (const std::runtime_error& e) {
      // The paper's step (3 -> 4 MW at 9 m/s by default) needs both powers below what the wind
      // gives; a smaller turbine has the grid below all the same.
      std::printf("first-order step identification skipped: %s\n", e.what());
    }
    const auto worst = print_loop_grid(turbine, controller, grid_);
    if (grid_.design) {
      const auto d = design_schedule(turbine, controller, grid_, worst);
      return d.gain_margin_db >= 6.0 && d.phase_margin_deg >= 45.0 ? 0 : 3;
    }
    return worst.shipped.gain_margin_db >= 6.0 && worst.shipped.phase_margin_deg >= 45.0 ? 0 : 3;
  }

 private:
  fs::path turbine_file_ = sim::data_path("configs/turbines") / "dtu10mw.yaml";
  fs::path controller_file_ = sim::data_path("configs/controllers") / "dtu10mw.yaml";
  fs::path csv_;
  LoopGridOptions grid_;
  sim::IdentificationSetup setup_;
  bool no_chirp_ = false;
};

}  // namespace

std::unique_ptr<Command> add_identify_command(CLI::App& app) {
  return std::make_unique<IdentifyCommand>(app);
}

}  // namespace farm::cli
