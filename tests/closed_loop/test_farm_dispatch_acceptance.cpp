// Acceptance tests of the farm controller on the real plant: the in-process farm run
// (sim::run_farm_scenario) of farm_row5_damaged_upstream and variants of it (a copy with YAML
// keys edited). Item 3 (a turbine whose status stops) needs statuses the in-process plant always
// delivers, so it runs at the FarmController level: farm_controller/tests/
// farm_controller_closed_loop_test.cpp. The measured figures are printed as "[ measured ]".
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/config/config_error.h"
#include "farm_controller/dispatch/farm_controller.h"
#include "farm_controller/tests/sum_rule.h"
#include "farmsim/lib/farm_simulation.h"
#include "paths.h"
#include "scenario/farm_scenario.h"
#include "turbine_agent/control/controller_config.h"

using namespace farm;

namespace {
// The shipped DTU 10 MW controller tracks the thrust this fraction below its limit.
double shipped_thrust_margin() {
  const auto turbine = core::load_turbine_config(test::config("turbines/dtu10mw.yaml"));
  return control::load_controller_config(test::config("controllers/dtu10mw.yaml"), turbine)
      .thrust.thrust_margin;
}

constexpr double kLimitKn = 450.0;  // T1's thrust limit from 600 s
const std::string kScenario = "farm_row5_damaged_upstream.yaml";

// A copy of the shipped scenario in a temporary folder with each `from` replaced by `to` (each
// must occur exactly once).
std::filesystem::path variant(const std::string& name,
                              const std::vector<std::pair<std::string, std::string>>& edits) {
  const auto dir = test::temp_dir("dispatch_acceptance_" + name);
  const auto file = test::scenario_copy(kScenario, dir, name + ".yaml");
  std::string text = test::read_file(file);
  for (const auto& [from, to] : edits) {
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << "'" << from << "' not in " << kScenario;
    if (pos == std::string::npos) continue;
    EXPECT_EQ(text.find(from, pos + 1), std::string::npos) << "'" << from << "' twice";
    text.replace(pos, from.size(), to);
  }
  test::write_file(file, text);
  return file;
}

struct FarmRun {
  sim::FarmScenario scenario;
  sim::FarmRunResult result;
};

FarmRun run(const std::filesystem::path& file) {
  FarmRun r{sim::load_farm_scenario(file), {}};
  r.result = sim::run_farm_scenario(r.scenario, sim::SeriesOutput::in_memory());
  return r;
}

// Runs a variant and removes its folder.
FarmRun run_variant(const std::string& name,
                    const std::vector<std::pair<std::string, std::string>>& edits) {
  const auto file = variant(name, edits);
  FarmRun r = run(file);
  std::filesystem::remove_all(file.parent_path());
  return r;
}

const std::vector<double>& farm_col(const FarmRun& r, const std::string& c) {
  return r.result.farm.column(c);
}
const std::vector<double>& turbine_col(const FarmRun& r, std::size_t i, const std::string& c) {
  return r.result.turbines[i].column(c);
}

// Mean of a over the samples with t in [t0, t1] (b given: of a - b).
double mean_over(const FarmRun& r, const std::vector<double>& a, double t0, double t1,
                 const std::vector<double>* b = nullptr) {
  const auto& t = farm_col(r, "Time_s");
  double s = 0;
  long n = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < t0 || t[k] > t1) continue;
    s += a[k] - (b ? (*b)[k] : 0.0);
    ++n;
  }
  return s / static_cast<double>(n);
}

double max_over(const FarmRun& r, const std::vector<double>& a, double t0, double t1) {
  const auto& t = farm_col(r, "Time_s");
  double m = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= t0 && t[k] <= t1) m = std::max(m, a[k]);
  }
  return m;
}

// RMS of the farm power minus the demand over [t0, t1], relative to the mean demand there.
double relative_rmse(const FarmRun& r, double t0, double t1) {
  const auto& t = farm_col(r, "Time_s");
  const auto& p = farm_col(r, "FarmPwr_kW");
  const auto& d = farm_col(r, "FarmDemand_kW");
  double sq = 0, dem = 0;
  long n = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < t0 || t[k] > t1) continue;
    sq += (p[k] - d[k]) * (p[k] - d[k]);
    dem += d[k];
    ++n;
  }
  return std::sqrt(sq / static_cast<double>(n)) / (dem / static_cast<double>(n));
}

// The first time from which |P - D| <= band D holds to the end of the run (+inf if never).
double settled_from(const FarmRun& r, double from_s, double band) {
  const auto& t = farm_col(r, "Time_s");
  const auto& p = farm_col(r, "FarmPwr_kW");
  const auto& d = farm_col(r, "FarmDemand_kW");
  double settled = std::numeric_limits<double>::infinity();
  for (std::size_t k = t.size(); k-- > 0;) {
    if (t[k] < from_s || std::abs(p[k] - d[k]) > band * d[k]) break;
    settled = t[k];
  }
  return settled;
}

// T1's true rotor thrust after it settled at its limit.
struct ThrustFigures {
  double mean_kn = 0, max_kn = 0;
};
ThrustFigures t1_thrust(const FarmRun& r, double from_s) {
  const auto& f = turbine_col(r, 0, "RotThrust_kN");
  return {mean_over(r, f, from_s, 1e9), max_over(r, f, from_s, 1e9)};
}

std::vector<double> rated_of(const sim::FarmScenario& s) {
  std::vector<double> rated;
  for (const auto& t : s.farm.turbines) rated.push_back(t.type->dynamics->generator.rated_power_w);
  return rated;
}

// A shadow FarmController with the scenario's config, fed the statuses the plant recorded at each
// dispatch step (power, available power, mode): its references must be the ones the plant then
// received (PwrRef_kW one output sample later), so its outputs are what the run's controller
// computed and sent. Checks the sum rule (farm_controller/tests/sum_rule.h) at every dispatch
// step, and that no reference the plant received exceeds the rated power.
struct ShadowStep {
  double t_s = 0;
  farmctl::PowerDispatcher::Outputs dispatch;
};
std::vector<ShadowStep> shadow_with_sum_rule(const FarmRun& r) {
  const auto& s = r.scenario;
  const std::vector<double> rated = rated_of(s);
  farmctl::FarmController shadow({*s.farm_controller, rated, s.control_step_s});
  const std::size_t n = rated.size();
  const auto& t = turbine_col(r, 0, "Time_s");
  std::vector<ShadowStep> steps;
  long settled = 0;
  for (std::size_t j = 0; j + 1 < t.size(); ++j) {
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_LE(turbine_col(r, i, "PwrRef_kW")[j] * 1e3, rated[i]) << "t = " << t[j];
    }
    const long k = std::lround(t[j] / s.control_step_s);
    if (!shadow.is_dispatch_step(k)) continue;
    farmctl::FarmController::Inputs in;
    in.step = k;
    for (std::size_t i = 0; i < n; ++i) {
      in.turbines.push_back(
          {turbine_col(r, i, "GenPwr_kW")[j] * 1e3, turbine_col(r, i, "PwrAvail_kW")[j] * 1e3,
           static_cast<farmctl::TurbineMode>(std::lround(turbine_col(r, i, "Mode")[j])), k, true});
    }
    const auto o = shadow.step(in);
    const std::string where = "t = " + std::to_string(t[j]) + " s";
    const double transfer = farmctl::testing::expect_sum_rule(o.dispatch, rated, where);
    if (transfer < 1e3) ++settled;
    for (std::size_t i = 0; i < n; ++i) {
      const double sent = turbine_col(r, i, "PwrRef_kW")[j + 1] * 1e3;
      EXPECT_NEAR(o.dispatch.turbines[i].power_reference_w, sent, 1.0 + 1e-9 * sent)
          << where << ", turbine " << i + 1 << ": the shadow does not reproduce the run";
    }
    steps.push_back({t[j], o.dispatch});
  }
  // Transfers are events: most of the time the references add up to D + u exactly.
  EXPECT_GT(settled, 9 * static_cast<long>(steps.size()) / 10);
  return steps;
}

// The anti-windup variant: no damage; the demand 12 MW, 20 MW (above the ~14.6 MW the row has)
// from 150 s, 12 MW again from 450 s.
FarmRun run_above_capacity() {
  return run_variant(
      "above_capacity",
      {{"demand: {type: fraction_of_available, base_fraction: 0.70, amplitude_fraction: 0.05}",
        "demand: {type: steps, initial: 12.0e6, times_s: [150, 450], values: [20.0e6, 12.0e6]}"},
       {"duration_s: 1200", "duration_s: 600"},
       {"  health:\n    - turbine: 1\n      states: [{from_s: 600, thrust_limit_n: 450.0e3, "
        "label: damaged}]\n",
        ""}});
}

}  // namespace

// Item 1: demand below what the farm can give; T1 limited to 450 kN from 600 s. The farm tracks
// within 2 % RMS and T1, held at the reference that took it to its limit, gives what the limit
// allows: its true thrust settles at the limit and stays in thrust tracking.
TEST(FarmDispatchAcceptance, DamagedRowTracksDemandWithT1AtItsLimit) {
  const FarmRun r = run(test::config("scenarios/" + kScenario));
  const double rmse = relative_rmse(r, 60.0, 1200.0);
  const ThrustFigures f = t1_thrust(r, 700.0);
  std::cout << "[ measured ] tracking RMSE " << 100 * rmse << " % (60-1200 s), "
            << 100 * relative_rmse(r, 600.0, 1200.0) << " % (600-1200 s); T1 thrust from 700 s: "
            << "mean " << f.mean_kn << " kN, max " << f.max_kn << " kN (limit " << kLimitKn
            << ")\n";
  EXPECT_LT(rmse, 0.02);
  EXPECT_LT(relative_rmse(r, 600.0, 1200.0), 0.02);
  EXPECT_NEAR(f.mean_kn / kLimitKn, 1.0 - shipped_thrust_margin(), 0.01);
  EXPECT_LE(f.max_kn, 1.02 * kLimitKn);
  // In thrust tracking at every sample from 700 s: it does not fall out of its limit.
  const auto& t = turbine_col(r, 0, "Time_s");
  const auto& mode = turbine_col(r, 0, "Mode");
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= 700.0) {
      ASSERT_EQ(mode[k], 1.0) << "t = " << t[k];
    }
  }
  // No healthy turbine ends greedy: they have the headroom.
  for (std::size_t i = 1; i < 5; ++i) EXPECT_EQ(turbine_col(r, i, "Greedy").back(), 0.0) << i;
}

// The known problem the rule removes: sent its share (hold_at_limit: false), T1 falls out of
// thrust tracking as its share drifts down and ends well below its limit.
TEST(FarmDispatchAcceptance, SentItsShareT1FallsBelowItsLimit) {
  const FarmRun r = run_variant("share", {{"hold_at_limit: true", "hold_at_limit: false"}});
  const ThrustFigures f = t1_thrust(r, 700.0);
  std::cout << "[ measured ] without the hold: T1 thrust from 700 s: mean " << f.mean_kn
            << " kN, at the end " << turbine_col(r, 0, "RotThrust_kN").back() << " kN\n";
  EXPECT_LT(f.mean_kn, 0.98 * kLimitKn);
  EXPECT_LT(turbine_col(r, 0, "RotThrust_kN").back(), 0.92 * kLimitKn);
  EXPECT_LT(relative_rmse(r, 60.0, 1200.0), 0.02);  // the farm still tracks: others make it up
}

// Item 1, the baseline: without redistribution each turbine keeps its share, so the farm misses
// the demand by at least what T1 cannot give of its share (its loss: PwrRef - GenPwr, its
// reference being its share). In the shipped scenario T1's share is close to what its limit
// allows (~3.2 MW), so the loss is small; with the demand at 80 % of the start's available power
// instead of 70 % it is large, and redistribution removes it.
TEST(FarmDispatchAcceptance, WithoutRedistributionFarmMissesAtLeastT1sLoss) {
  const auto loss_and_miss = [](const FarmRun& r) {
    const double loss = 1e3 * mean_over(r, turbine_col(r, 0, "PwrRef_kW"), 600.0, 1200.0,
                                        &turbine_col(r, 0, "GenPwr_kW"));
    const double miss =
        1e3 * mean_over(r, farm_col(r, "FarmDemand_kW"), 600.0, 1200.0, &farm_col(r, "FarmPwr_kW"));
    return std::pair{loss, miss};
  };
  {
    const FarmRun base =
        run_variant("baseline", {{"redistribution: true", "redistribution: false"}});
    const auto [loss, miss] = loss_and_miss(base);
    std::cout << "[ measured ] shipped scenario without redistribution, 600-1200 s: T1 loss "
              << loss * 1e-3 << " kW, farm miss " << miss * 1e-3 << " kW\n";
    EXPECT_GT(loss, 0.0);
    EXPECT_GE(miss, loss);
  }
  const std::string heavier = "base_fraction: 0.80";
  const FarmRun base = run_variant(
      "heavier_baseline",
      {{"base_fraction: 0.70", heavier}, {"redistribution: true", "redistribution: false"}});
  const FarmRun redis = run_variant("heavier", {{"base_fraction: 0.70", heavier}});
  const auto [loss, miss] = loss_and_miss(base);
  const double demand_w = 1e3 * mean_over(base, farm_col(base, "FarmDemand_kW"), 600.0, 1200.0);
  const double redis_miss = loss_and_miss(redis).second;
  std::cout << "[ measured ] demand 80 %, 600-1200 s: without redistribution T1 loss "
            << loss * 1e-3 << " kW, farm miss " << miss * 1e-3 << " kW; with it, miss "
            << redis_miss * 1e-3 << " kW, RMSE " << 100 * relative_rmse(redis, 60.0, 1200.0)
            << " %, T1 thrust mean from 700 s " << t1_thrust(redis, 700.0).mean_kn << " kN\n";
  EXPECT_GT(loss, 0.03 * demand_w);  // a real loss, not noise
  EXPECT_GE(miss, loss);
  EXPECT_GT(relative_rmse(base, 600.0, 1200.0), 0.02);
  EXPECT_LT(std::abs(redis_miss), 0.05 * loss);
  EXPECT_LT(relative_rmse(redis, 60.0, 1200.0), 0.02);
  EXPECT_NEAR(t1_thrust(redis, 700.0).mean_kn / kLimitKn, 1.0 - shipped_thrust_margin(), 0.01);
}

// Item 2: a demand above what the farm can give saturates every turbine (all greedy, the farm at
// its available power) and the integral does not wind up (it stays within its bound, at or below
// 0, while every turbine is saturated); when the demand falls back the farm tracks again within
// 60 s, with no overshoot beyond 5 % either way.
// (Falling back to 10 MW instead, a 33 % step from greedy, the DTU 10 MW's own response dips
// ~13 % below its references some 20 s later, its rotor speed undershooting the derated set
// point; the integral halves that dip and then overshoots by ~6 %, as it does after an unsaturated
// 14 -> 10 MW step: not windup.)
TEST(FarmDispatchAcceptance, AntiWindupAfterDemandAboveCapacity) {
  const FarmRun r = run_above_capacity();
  const auto& t = farm_col(r, "Time_s");
  const auto& p = farm_col(r, "FarmPwr_kW");
  const auto& d = farm_col(r, "FarmDemand_kW");
  const auto& avail = farm_col(r, "FarmPwrAvail_kW");
  double lowest = std::numeric_limits<double>::infinity();
  double highest = -lowest;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= 250.0 && t[k] < 450.0) {
      EXPECT_NEAR(d[k], 20.0e3, 1e-9);
      EXPECT_LT(avail[k], 0.8 * d[k]) << "t = " << t[k];  // the demand is out of reach
      for (std::size_t i = 0; i < 5; ++i) {
        ASSERT_EQ(turbine_col(r, i, "Greedy")[k], 1.0) << "t = " << t[k] << ", turbine " << i + 1;
      }
    }
    if (t[k] >= 451.0) {
      lowest = std::min(lowest, p[k] / d[k] - 1.0);
      highest = std::max(highest, p[k] / d[k] - 1.0);
    }
  }
  // The farm gives what it has: its power is its available power.
  EXPECT_NEAR(mean_over(r, p, 250.0, 449.0) / mean_over(r, avail, 250.0, 449.0), 1.0, 0.005);
  // The integral while saturated, from the controller's own outputs.
  double u_min = 0, u_max = -std::numeric_limits<double>::infinity(), u_release = 0;
  for (const auto& st : shadow_with_sum_rule(r)) {
    if (st.t_s >= 250.0 && st.t_s < 450.0) {
      EXPECT_TRUE(st.dispatch.infeasible) << "t = " << st.t_s;  // C out of reach
      u_min = std::min(u_min, st.dispatch.integral_w);
      u_max = std::max(u_max, st.dispatch.integral_w);
    }
    if (st.t_s == 450.0) u_release = st.dispatch.integral_w;
  }
  const double recovery_s = settled_from(r, 450.0, 0.02) - 450.0;
  std::cout << "[ measured ] anti-windup: integral while saturated in [" << u_min * 1e-3 << ", "
            << u_max * 1e-3 << "] kW, " << u_release * 1e-3 << " kW at the step down; within 2 % "
            << "of the demand " << recovery_s << " s after it; overshoot " << 100 * highest
            << " % above, " << -100 * lowest << " % below\n";
  EXPECT_LE(u_max, 0.0);
  EXPECT_GT(u_min, -0.02 * 12.0e6);
  EXPECT_GT(relative_rmse(r, 250.0, 449.0), 0.2);  // really saturated, not tracking
  EXPECT_LE(recovery_s, 60.0);
  EXPECT_LT(highest, 0.05);
  EXPECT_GT(lowest, -0.05);
  EXPECT_LT(relative_rmse(r, 510.0, 600.0), 0.02);
}

// Item 4: at every dispatch step the references sent add up to the demand plus the integral
// compensation, which stays within its anti-windup bound, and no turbine is asked for more than
// its rated power; on the damaged row (held turbine, its surplus over its share) and on the
// above-capacity variant (every turbine saturated, infeasible command).
TEST(FarmDispatchAcceptance, SumRuleAtEveryDispatchStep) {
  const auto damaged = shadow_with_sum_rule(run(test::config("scenarios/" + kScenario)));
  EXPECT_EQ(damaged.size(), 1200u);
  long held = 0, surplus = 0;
  for (const auto& st : damaged) {
    held += st.dispatch.turbines[0].held;
    surplus += st.dispatch.deficit_w < 0;
  }
  EXPECT_GT(held, 500);     // T1 held at its limit from ~645 s ...
  EXPECT_GT(surplus, 100);  // ... and often giving more than its share
  const auto saturated = shadow_with_sum_rule(run_above_capacity());
  EXPECT_EQ(saturated.size(), 600u);
  long infeasible = 0;
  for (const auto& st : saturated) infeasible += st.dispatch.infeasible;
  EXPECT_GT(infeasible, 250);
}

// Item 5, through the farm-scenario loader: bad input is a ConfigError at load time naming the
// scenario file and the key.
TEST(FarmDispatchAcceptance, BadFarmControllerInputNamesScenarioFileAndKey) {
  struct Case {
    std::string name, from, to, where;
  };
  const std::string demand =
      "demand: {type: fraction_of_available, base_fraction: 0.70, amplitude_fraction: 0.05}";
  const std::string state = "states: [{from_s: 600, thrust_limit_n: 450.0e3, label: damaged}]";
  const std::vector<Case> cases = {
      {"negative_demand", demand, "demand: -1.0e6", "farm_controller.demand"},
      {"nan_demand", demand, "demand: {type: constant, value: .nan}",
       "farm_controller.demand.value"},
      {"unknown_turbine", "- turbine: 1", "- turbine: 6", "farm_controller.health[0].turbine"},
      {"zero_limit", "thrust_limit_n: 450.0e3", "thrust_limit_n: 0",
       "farm_controller.health[0].states[0].thrust_limit_n"},
      {"negative_limit", "thrust_limit_n: 450.0e3", "thrust_limit_n: -450.0e3",
       "farm_controller.health[0].states[0].thrust_limit_n"},
      {"overlap", state,
       "states: [{from_s: 600, until_s: 900, thrust_limit_n: 450.0e3}, "
       "{from_s: 850, thrust_limit_n: 400.0e3}]",
       "farm_controller.health[0].states[1].from_s"},
  };
  for (const auto& c : cases) {
    const auto file = variant(c.name, {{c.from, c.to}});
    try {
      sim::load_farm_scenario(file);
      ADD_FAILURE() << c.name << ": no error";
    } catch (const core::ConfigError& e) {
      EXPECT_EQ(std::filesystem::path(e.file()), file) << c.name << ": " << e.what();
      EXPECT_EQ(e.where(), c.where) << c.name << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
    std::filesystem::remove_all(file.parent_path());
  }
}
