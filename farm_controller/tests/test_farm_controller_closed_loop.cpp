// FarmController (demand, health schedule and dispatcher from a `farm_controller:` block) in
// closed loop with the simulated farm (sim_farm.h). A turbine whose
// status stops is lost and its share is taken over by the others within 30 s. The in-process
// plant always delivers every status, so this runs at the FarmController level; the sum rule
// (item 4, sum_rule.h) is checked at every dispatch step on the way.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include "farm_controller/dispatch/dispatch_config.h"
#include "farm_controller/dispatch/farm_controller.h"
#include "sim_farm.h"
#include "sum_rule.h"

using namespace farm::farmctl;
using namespace farm::farmctl::testing;

namespace {

const std::vector<int> kRow = {1, 2, 3, 4, 5};

FarmController controller_from(const std::string& yaml, const SimFarm& farm) {
  const auto c = load_dispatch_config(write_file(scratch_dir() / "scenario.yaml", yaml), kRow);
  return FarmController({c, farm.rated(), SimFarm::kControlStepS});
}

std::vector<double> at_fraction(const SimFarm& f, double fraction) {
  std::vector<double> p;
  for (const auto& t : f.turbines()) p.push_back(fraction * t.available_w);
  return p;
}

// The first time from which |P - D| <= band D holds to the end of the run (+inf if never).
double settled_from(const RunLog& log, double from_s, double band) {
  double t_settled = kInf;
  for (std::size_t k = log.t_s.size(); k-- > 0;) {
    if (log.t_s[k] < from_s) break;
    if (std::abs(log.farm_power_w[k] - log.demand_w[k]) > band * log.demand_w[k]) break;
    t_settled = log.t_s[k];
  }
  return t_settled;
}

}  // namespace

// Turbine 3 (index 2) trips at 300 s and its status stops there (the bus keeps the last sample).
// After stale_after_steps (default 3 M = 30 control steps) it is lost; the others take over its
// whole share and the farm is back within 2 % of the demand within 30 s of the loss.
TEST(FarmControllerLoss, LostTurbineShareTakenOverWithin30s) {
  auto turbines = row5();
  turbines[2].trip_from_s = 300.0;
  turbines[2].status_frozen_from_s = 300.0;
  SimFarm farm(turbines);
  FarmController fc = controller_from(
      "farm_controller:\n  period_steps: 10\n  demand: 21.7e6\n  dispatch: {split: proportional}\n",
      farm);
  const auto log = farm.run(fc, 600.0, at_fraction(farm, 0.7));
  const double demand = 21.7e6;
  for (std::size_t k = 0; k < log.t_s.size(); ++k) {
    const double t = log.t_s[k];
    expect_sum_rule(log.outputs[k], farm.rated(), "t = " + std::to_string(t));
    EXPECT_EQ(log.outputs[k].turbines[2].lost, t >= 303.0 - 1e-9) << "t = " << t;
  }
  // Tracking before the loss, and the takeover after it.
  EXPECT_LT(relative_rms(log, 60.0, 300.0), 0.002);
  const double takeover_s = settled_from(log, 300.0, 0.02) - 300.0;
  std::cout << "[ measured ] lost turbine: farm within 2 % of the demand " << takeover_s
            << " s after the loss\n";
  EXPECT_LE(takeover_s, 30.0);
  EXPECT_LT(relative_rms(log, 330.0), 0.002);
  const auto& last = log.outputs.back();
  EXPECT_EQ(last.lost_count, 1);
  EXPECT_LT(last.turbines[2].power_reference_w, 1.0);
  EXPECT_NEAR(last.redistributed_w, demand * 5.5 / 31.0, 1e-3 * demand);  // its whole share
  EXPECT_NEAR(log.farm_power_w.back(), demand, 1e-4 * demand);
}

// The damaged turbine (1, index 0: 450 kN allowing 3 MW of its 4.9 MW share from 100 s) is held at
// its limit, then lost at 400 s. Its held reference is dropped, and the others take over what it
// gave within 30 s; the loss of a constrained turbine is no different from any other.
TEST(FarmControllerLoss, LostConstrainedTurbineTakenOverWithin30s) {
  auto turbines = row5();
  turbines[0].thrust_cap_w = 3.0e6;
  turbines[0].thrust_from_s = 100.0;
  turbines[0].trip_from_s = 400.0;
  turbines[0].status_frozen_from_s = 400.0;
  SimFarm farm(turbines);
  FarmController fc = controller_from(
      "farm_controller:\n  period_steps: 10\n  demand: 19.0e6\n"
      "  health:\n    - turbine: 1\n      states: [{from_s: 100, thrust_limit_n: 450.0e3}]\n",
      farm);
  const auto log = farm.run(fc, 600.0, at_fraction(farm, 0.6));
  const double demand = 19.0e6;
  for (std::size_t k = 0; k < log.t_s.size(); ++k) {
    const double t = log.t_s[k];
    const auto& o = log.outputs[k];
    expect_sum_rule(o, farm.rated(), "t = " + std::to_string(t));
    if (t >= 102.0 && t < 400.0) {
      EXPECT_TRUE(o.turbines[0].held) << "t = " << t;
      EXPECT_EQ(o.turbines[0].thrust_limit_n, 450.0e3);
    }
    if (t >= 403.0) {
      EXPECT_TRUE(o.turbines[0].lost) << "t = " << t;
      EXPECT_FALSE(o.turbines[0].held) << "t = " << t;
    }
  }
  EXPECT_NEAR(log.power_w[static_cast<std::size_t>(399)][0], 3.0e6, 1e3);  // at its limit
  EXPECT_LT(relative_rms(log, 150.0, 400.0), 0.002);
  const double takeover_s = settled_from(log, 400.0, 0.02) - 400.0;
  std::cout << "[ measured ] lost constrained turbine: farm within 2 % of the demand " << takeover_s
            << " s after the loss\n";
  EXPECT_LE(takeover_s, 30.0);
  EXPECT_LT(log.outputs.back().turbines[0].power_reference_w, 1.0);
  EXPECT_NEAR(log.farm_power_w.back(), demand, 1e-4 * demand);
}
