// `farmsim study table2 --out DIR`: the seed paper's Table II (thrust limits 500 to 425 kN at
// 9 m/s) on this plant, beside the paper's figures.
#include <cmath>
#include <cstdio>

#include "farmsim/commands/command.h"
#include "farmsim/lib/output_folder.h"
#include "farmsim/lib/results.h"
#include "farmsim/lib/study_table2.h"

namespace fs = std::filesystem;

namespace farm::cli {
namespace {

class StudyTable2Command final : public Command {
 public:
  explicit StudyTable2Command(CLI::App& study)
      : Command(study.add_subcommand("table2", "the seed paper's Table II on this plant")) {
    app_->add_flag("--turbulent", turbulent_,
                   "use paper_turbulent_9ms (TI 5 %) instead of uniform 9 m/s");
    app_->add_option("--out", out_dir_, "output folder")->required();
    app_->add_flag("--force", force_,
                   "write into an existing folder farmsim did not create (only its own files)");
    app_->add_flag("--no-plots", no_plots_, "skip the PNG plots");
  }

  int run() override {
    sim::claim_output_folder(out_dir_, force_, "study table2");
    const fs::path scenario_file =
        sim::data_path("configs/scenarios") /
        (turbulent_ ? "paper_turbulent_9ms.yaml" : "paper_uniform_9ms.yaml");
    const sim::Scenario s = sim::load_scenario(scenario_file);
    const auto rows = sim::run_table2(s, {500e3, 475e3, 450e3, 425e3}, out_dir_, !no_plots_);
    std::printf(
        "Table II (%s): this plant | paper (SOWFA, max thrust about 512 kN unconstrained)\n",
        s.name.c_str());
    std::printf(
        "dF %% = (F_max,unconstrained - F_max) / F_max,unconstrained (ours); paper's dF %% = "
        "(F_max,unconstrained - F_ref) / F_max,unconstrained\n");
    std::printf("%8s %10s %9s %11s %11s %9s | %9s %11s %9s\n", "F_ref", "F_max", "dF %",
                "paper's dF%", "dP_max MW", "dP %", "dF %", "dP_max MW", "dP %");
    for (const auto& r : rows) print_row(r);
    std::printf("results: %s\n", fs::absolute(out_dir_ / "table2.csv").string().c_str());
    return 0;
  }

 private:
  static void print_row(const sim::Table2Row& r) {
    if (std::isnan(r.thrust_ref_kN)) {
      std::printf("%8s %10.1f %9s %11s %11s %9s |\n", "none", r.max_thrust_kN, "-", "-", "-", "-");
      return;
    }
    const sim::PaperTable2Row* p = nullptr;
    for (const auto& q : sim::paper_table2())
      if (q.thrust_ref_kN == r.thrust_ref_kN) p = &q;
    std::printf("%8.0f %10.1f %9.2f %11.2f %11.4f %9.2f | %9.2f %11.4f %9.1f\n", r.thrust_ref_kN,
                r.max_thrust_kN, r.thrust_reduction_pct, r.paper_thrust_reduction_pct,
                r.max_power_loss_MW, r.power_reduction_pct, p->thrust_reduction_pct,
                p->max_power_loss_MW, p->power_reduction_pct);
  }

  bool turbulent_ = false, no_plots_ = false, force_ = false;
  fs::path out_dir_;
};

}  // namespace

std::unique_ptr<Command> add_study_table2_command(CLI::App& study) {
  return std::make_unique<StudyTable2Command>(study);
}

}  // namespace farm::cli
