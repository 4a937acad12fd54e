#pragma once
// The seed paper's Table II on our plant: the scenario run without a thrust limit and with each
// limit in turn. Per row (as the paper computes them):
//   max_thrust_kN          largest true thrust of the run
//   thrust_reduction_pct   (F_max,unconstrained - F_max) / F_max,unconstrained  (ours: what the
//                          turbine's largest thrust became)
//   paper_thrust_reduction_pct  (F_max,unconstrained - F_ref) / F_max,unconstrained (the paper's
//                          metric: every row of its Table II back-solves to it,
//                          docs/thrust_control.md)
//   max_power_loss_MW      largest drop of generated power against the unconstrained run,
//                          max_t (P_unconstrained(t) - P(t))
//   power_reduction_pct    max_power_loss / P_base, P_base = P_ref(0) (3.5 MW in the paper, the
//                          base of its reference; the paper does not state it,
//                          docs/thrust_control.md)
#include <filesystem>
#include <vector>

#include "farmsim/lib/scenario.h"

namespace farm::sim {

struct Table2Row {
  double thrust_ref_kN = 0;  // NaN: unconstrained
  double max_thrust_kN = 0;
  double thrust_reduction_pct = 0;
  double paper_thrust_reduction_pct = 0;
  double max_power_loss_MW = 0;
  double power_reduction_pct = 0;
  long mode_switches = 0;
  double time_above_limit_s = 0;
};

struct PaperTable2Row {
  double thrust_ref_kN, thrust_reduction_pct, max_power_loss_MW, power_reduction_pct;
};
const std::vector<PaperTable2Row>& paper_table2();

// Runs the study; writes each run's results folder under out_dir/runs/ and
// out_dir/table2.csv. `plots` also draws the per-run plots and out_dir/table2.png.
std::vector<Table2Row> run_table2(const Scenario& scenario, const std::vector<double>& limits_n,
                                  const std::filesystem::path& out_dir, bool plots);

}  // namespace farm::sim
