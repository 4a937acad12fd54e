#pragma once
// The thrust-margin study: one single-turbine scenario run with the thrust loop tracking a
// margin m below the limit, F_t = (1 - m) F_ref, for each margin in turn. Per row:
//   peak            max_t F_T(t) / F_ref(t)                      (true thrust)
//   above_limit     time with F_T > F_ref, and with F_T > 1.02 F_ref (s and fraction of the run)
//   tower DEL       1 Hz damage-equivalent tower-base moment (Woehler m = 4, summary.h)
//   energy lost     E(m = 0) - E(m): what the margin costs against tracking the limit itself
// What a user reads to choose the margin for a turbulence intensity (the controller's
// thrust_control.thrust_margin, or a scenario's thrust_margin).
#include <filesystem>
#include <vector>

#include "farmsim/lib/scenario.h"

namespace farm::sim {

struct ThrustMarginRow {
  double margin = 0;
  double peak_ratio = 0;
  double time_above_limit_s = 0;
  double time_above_2pct_s = 0;
  double fraction_above_2pct = 0;
  double tower_del_kNm = 0;
  double energy_MWh = 0;
  double energy_lost_MWh = 0;
};

// Throws std::invalid_argument when the scenario has no thrust limit or a margin is outside
// [0, 0.5). Writes out_dir/thrust_margin.csv (and thrust_margin.png with `plots`).
std::vector<ThrustMarginRow> run_thrust_margin_study(const Scenario& scenario,
                                                     std::vector<double> margins,
                                                     const std::filesystem::path& out_dir,
                                                     bool plots);

}  // namespace farm::sim
