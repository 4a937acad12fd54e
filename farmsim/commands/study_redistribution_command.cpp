// `farmsim study redistribution SCENARIO --out DIR`: a farm scenario with and without the farm
// controller's redistribution of power away from load-constrained turbines, compared in one CSV.
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/config/config_error.h"
#include "farmsim/commands/command.h"
#include "farmsim/lib/farm_simulation.h"
#include "farmsim/lib/output_folder.h"
#include "farmsim/lib/results.h"

namespace fs = std::filesystem;

namespace farm::cli {
namespace {

class StudyRedistributionCommand final : public Command {
 public:
  explicit StudyRedistributionCommand(CLI::App& study)
      : Command(study.add_subcommand(
            "redistribution", "a farm scenario run with and without redistribution, compared")) {
    app_->add_option("scenario", scenario_file_, "farm scenario with a farm_controller block")
        ->required();
    app_->add_option("--out", out_dir_, "output folder")->required();
    app_->add_flag("--force", force_,
                   "write into an existing folder farmsim did not create (only its own files)");
    app_->add_flag("--no-plots", no_plots_, "skip the PNG plots");
  }

  int run() override {
    sim::claim_output_folder(out_dir_, force_, "study redistribution");
    sim::FarmScenario s = sim::load_farm_scenario(scenario_file_);
    if (!s.farm_controller) {
      throw core::ConfigError(scenario_file_.string(), "farm_controller",
                              "missing: the redistribution study needs a farm controller");
    }
    fs::create_directories(out_dir_);
    const fs::path csv = out_dir_ / "comparison.csv";
    std::FILE* f = std::fopen(csv.c_str(), "w");
    if (!f) throw std::runtime_error("cannot write " + csv.string());
    std::fprintf(f,
                 "case,demand_energy_MWh,energy_MWh,power_rmse_MW,max_abs_error_MW,"
                 "redistributed_energy_MWh,pjm_composite\n");
    std::printf("%-26s %12s %12s %10s %12s %14s %6s\n", "case", "demand MWh", "energy MWh",
                "RMSE MW", "max err MW", "redistrib. MWh", "PJM");
    for (bool redistribute : {true, false}) {
      s.farm_controller->dispatch.redistribution = redistribute;
      const auto r = sim::run_farm_scenario(s, sim::SeriesOutput::in_memory());
      const std::string name = redistribute ? "with_redistribution" : "without_redistribution";
      sim::write_farm_results(out_dir_ / name, s, r, {!no_plots_, "inproc"});
      const auto& fm = r.summary["farm"];
      const double pjm =
          fm["pjm_score"].is_null() ? NAN : fm["pjm_score"]["composite"].get<double>();
      const double demand = fm["demand_energy_MWh"].get<double>(),
                   energy = fm["energy_MWh_after_transient"].get<double>(),
                   rmse = fm["power_rmse_MW"].get<double>(),
                   max_error = fm["max_abs_error_MW"].get<double>(),
                   moved = fm["redistributed_energy_MWh"].get<double>();
      std::fprintf(f, "%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f\n", name.c_str(), demand, energy, rmse,
                   max_error, moved, pjm);
      std::printf("%-26s %12.4f %12.4f %10.4f %12.4f %14.4f %6.3f\n", name.c_str(), demand, energy,
                  rmse, max_error, moved, pjm);
    }
    std::fclose(f);
    std::printf("results: %s\n", fs::absolute(out_dir_).string().c_str());
    return 0;
  }

 private:
  fs::path scenario_file_, out_dir_;
  bool no_plots_ = false;
  bool force_ = false;
};

}  // namespace

std::unique_ptr<Command> add_study_redistribution_command(CLI::App& study) {
  return std::make_unique<StudyRedistributionCommand>(study);
}

}  // namespace farm::cli
