// `farmsim study wake-models FARM --out DIR`: the row power along the farm's main direction for
// every wake model and rotor grid (farmsim/lib/study_wake_models.h).
#include "farmsim/commands/command.h"
#include "farmsim/commands/validators.h"
#include "farmsim/lib/output_folder.h"
#include "farmsim/lib/study_wake_models.h"

namespace fs = std::filesystem;

namespace farm::cli {
namespace {

class StudyWakeModelsCommand final : public Command {
 public:
  explicit StudyWakeModelsCommand(CLI::App& study)
      : Command(
            study.add_subcommand("wake-models",
                                 "row power along a farm's main direction for every wake model and "
                                 "grid")) {
    app_->add_option("farm", farm_file_, "farm YAML (ours or FLORIS input)")->required();
    app_->add_option("--out", out_dir_, "output folder")->required();
    app_->add_flag("--force", force_,
                   "write into an existing folder farmsim did not create (only its own files)");
    app_->add_option("--sigma", options_.sigma_deg,
                     "direction uncertainty, standard deviation in deg (default 5; 0: none)")
        ->check(finite_in(0.0, 90.0, "deg"));
    app_->add_option("--direction", options_.direction_deg,
                     "main direction, deg (default: the farm's)")
        ->check(finite_in(0.0, 360.0, "deg"));
    app_->add_option("--direction-step", options_.direction_step_deg, "deg (default 1)")
        ->check(finite_in(0.0, 90.0, "deg", true));
    app_->add_option("--wind-speed", options_.wind_speed_m_s, "m/s (default: the farm's)")
        ->check(finite_in(0.0, 50.0, "m/s", true));
    app_->add_option("--ti", options_.turbulence_intensity, "ambient TI (default: the farm's)")
        ->check(finite_in(0.0, 0.5, ""));
    app_->add_flag("--no-plots", no_plots_, "skip the PNG plot");
  }

  int run() override {
    sim::claim_output_folder(out_dir_, force_, "study wake-models");
    return sim::wake_models_command(farm_file_, out_dir_, options_, !no_plots_);
  }

 private:
  fs::path farm_file_, out_dir_;
  sim::WakeModelStudyOptions options_;
  bool no_plots_ = false;
  bool force_ = false;
};

}  // namespace

std::unique_ptr<Command> add_study_wake_models_command(CLI::App& study) {
  return std::make_unique<StudyWakeModelsCommand>(study);
}

}  // namespace farm::cli
