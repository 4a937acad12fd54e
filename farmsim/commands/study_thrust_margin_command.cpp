// `farmsim study thrust-margin SCENARIO --out DIR`: the single-turbine scenario once for each
// margin m, the thrust loop tracking (1 - m) F_ref; peaks, time above the limit, DEL, energy.
#include <cstdio>
#include <stdexcept>

#include "core/config/config_error.h"
#include "farmsim/commands/command.h"
#include "farmsim/lib/output_folder.h"
#include "farmsim/lib/study_thrust_margin.h"

namespace fs = std::filesystem;

namespace farm::cli {
namespace {

class StudyThrustMarginCommand final : public Command {
 public:
  explicit StudyThrustMarginCommand(CLI::App& study)
      : Command(study.add_subcommand(
            "thrust-margin", "a single-turbine scenario for each thrust margin below its limit")) {
    app_->add_option("scenario", scenario_file_, "scenario YAML (with a thrust limit)")->required();
    app_->add_option("--out", out_dir_, "output folder")->required();
    app_->add_flag("--force", force_,
                   "write into an existing folder farmsim did not create (only its own files)");
    app_->add_option("--margins", margins_,
                     "fractions of the limit (default 0 0.01 0.02 0.03 0.04 0.05 0.07 0.1)")
        ->delimiter(',');
    app_->add_flag("--no-plots", no_plots_, "skip the PNG plot");
  }

  int run() override {
    sim::claim_output_folder(out_dir_, force_, "study thrust-margin");
    const sim::Scenario s = sim::load_scenario(scenario_file_);
    std::vector<sim::ThrustMarginRow> rows;
    try {
      rows = sim::run_thrust_margin_study(s, margins_, out_dir_, !no_plots_);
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
    std::printf("results: %s\n", fs::absolute(out_dir_ / "thrust_margin.csv").string().c_str());
    return 0;
  }

 private:
  fs::path scenario_file_, out_dir_;
  std::vector<double> margins_{0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.07, 0.10};
  bool no_plots_ = false;
  bool force_ = false;
};

}  // namespace

std::unique_ptr<Command> add_study_thrust_margin_command(CLI::App& study) {
  return std::make_unique<StudyThrustMarginCommand>(study);
}

}  // namespace farm::cli
