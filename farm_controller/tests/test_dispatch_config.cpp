// The `farm_controller:` block: options, defaults, errors naming the key; and FarmController,
// which composes demand, health and dispatch from it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/config/config_error.h"
#include "farm_controller/dispatch/dispatch_config.h"
#include "farm_controller/dispatch/farm_controller.h"
#include "sim_farm.h"

using namespace farm::farmctl;
using farm::farmctl::testing::scratch_dir;
using farm::farmctl::testing::write_file;

namespace {

const std::vector<int> kRow = {1, 2, 3, 4, 5};

// The row scenario's block (farm_row5_damaged_upstream).
const char* kRowBlock =
    "name: row\n"
    "duration_s: 900\n"
    "farm_controller:\n"
    "  period_steps: 20\n"
    "  demand: {type: fraction_of_available, base_fraction: 0.70, amplitude_fraction: 0.05}\n"
    "  dispatch:\n"
    "    split: equal\n"
    "    redistribution: false\n"
    "    integral_time_s: 30\n"
    "    response_time_constant_s: 4\n"
    "    transfer_time_constant_s: 8\n"
    "    saturation_tolerance_fraction: 0.02\n"
    "    saturation_tolerance_w: 5.0e4\n"
    "  health:\n"
    "    - turbine: 1\n"
    "      states: [{from_s: 600, thrust_limit_n: 450.0e3, label: damaged}]\n";

std::string error_where(const std::string& yaml) {
  try {
    load_dispatch_config(write_file(scratch_dir() / "scenario.yaml", yaml), kRow);
  } catch (const farm::core::ConfigError& e) {
    return e.where();
  }
  return "(no error)";
}

std::string block(const std::string& body) {
  return "farm_controller:\n  demand: 20.0e6\n" + body;
}

}  // namespace

TEST(DispatchConfig, ParsesTheBlockAndItsDefaults) {
  const auto c = load_dispatch_config(write_file(scratch_dir() / "s.yaml", kRowBlock), kRow);
  EXPECT_EQ(c.period_steps, 20);
  EXPECT_EQ(c.demand_type, "fraction_of_available");
  EXPECT_EQ(c.demand.base_fraction, 0.70);
  EXPECT_EQ(c.demand.amplitude_fraction, 0.05);
  EXPECT_EQ(c.dispatch.split, Split::kEqual);
  EXPECT_FALSE(c.dispatch.redistribution);
  EXPECT_EQ(c.dispatch.integral_time_s, 30.0);
  EXPECT_EQ(c.dispatch.response_time_constant_s, 4.0);
  EXPECT_EQ(c.dispatch.transfer_time_constant_s, 8.0);
  EXPECT_EQ(c.dispatch.stale_after_steps, 60);  // default: 3 periods
  EXPECT_EQ(c.dispatch.saturation_tolerance_fraction, 0.02);
  EXPECT_EQ(c.dispatch.saturation_tolerance_w, 5.0e4);
  EXPECT_EQ(c.health.turbines[0].at(0).thrust_limit_n, 450.0e3);

  const auto d = load_dispatch_config(write_file(scratch_dir() / "d.yaml", block("")), kRow);
  EXPECT_EQ(d.period_steps, 1);
  EXPECT_EQ(d.dispatch.split, Split::kProportional);
  EXPECT_TRUE(d.dispatch.redistribution);
  EXPECT_EQ(d.dispatch.stale_after_steps, 3);
  EXPECT_TRUE(d.dispatch.hold_at_limit);
  EXPECT_TRUE(make_dispatcher_parameters(d.dispatch, std::vector<double>(5, 10.0e6)).hold_at_limit);
  const auto no_hold = load_dispatch_config(
      write_file(scratch_dir() / "h.yaml", block("  dispatch: {hold_at_limit: false}\n")), kRow);
  EXPECT_FALSE(
      make_dispatcher_parameters(no_hold.dispatch, std::vector<double>(5, 10.0e6)).hold_at_limit);
  const auto p = make_dispatcher_parameters(c.dispatch, std::vector<double>(5, 10.0e6));
  EXPECT_EQ(p.rated_power_w.size(), 5u);
  EXPECT_EQ(p.transfer_time_constant_s, 8.0);
  EXPECT_NO_THROW(PowerDispatcher{p});
}

TEST(DispatchConfig, ErrorsNameTheKey) {
  EXPECT_EQ(error_where("name: x\n"), "farm_controller");
  EXPECT_EQ(error_where("farm_controller:\n  period_steps: 20\n"), "farm_controller.demand");
  EXPECT_EQ(error_where(block("  period_steps: 0\n")), "farm_controller.period_steps");
  EXPECT_EQ(error_where(block("  period_steps: 2.5\n")), "farm_controller.period_steps");
  EXPECT_EQ(error_where(block("  perod_steps: 20\n")), "farm_controller.perod_steps");
  EXPECT_EQ(error_where(block("  dispatch: {split: biggest}\n")), "farm_controller.dispatch.split");
  EXPECT_EQ(error_where(block("  dispatch: {redistribution: maybe}\n")),
            "farm_controller.dispatch.redistribution");
  EXPECT_EQ(error_where(block("  dispatch: {integral_time_s: 0}\n")),
            "farm_controller.dispatch.integral_time_s");
  EXPECT_EQ(error_where(block("  dispatch: {response_time_constant_s: -1}\n")),
            "farm_controller.dispatch.response_time_constant_s");
  EXPECT_EQ(error_where(block("  dispatch: {stale_after_steps: -2}\n")),
            "farm_controller.dispatch.stale_after_steps");
  EXPECT_EQ(error_where(block("  dispatch: {saturation_tolerance_fraction: 1}\n")),
            "farm_controller.dispatch.saturation_tolerance_fraction");
  EXPECT_EQ(error_where(block("  dispatch: {integral_time: 20}\n")),
            "farm_controller.dispatch.integral_time");
  EXPECT_EQ(error_where(block("  health: {turbine: 1}\n")), "farm_controller.health");
  EXPECT_EQ(error_where(block("  dispatch: {hold_at_limit: often}\n")),
            "farm_controller.dispatch.hold_at_limit");
  // The file is named too.
  const auto file = write_file(scratch_dir() / "named.yaml", block("  dispatch: {split: x}\n"));
  try {
    load_dispatch_config(file, kRow);
    FAIL();
  } catch (const farm::core::ConfigError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_NE(std::string(e.what()).find("proportional"), std::string::npos);
  }
}

// Bad input is a ConfigError at load time whose message names the
// file and the key (and the bad value), for each kind the issue lists.
TEST(DispatchConfig, BadInputNamesFileAndKey) {
  struct Case {
    std::string body, where, says;
  };
  const std::string health = "  demand: 20.0e6\n  health:\n    - turbine: ";
  const std::vector<Case> cases = {
      {"  demand: -5.0e6\n", "farm_controller.demand", "-5"},
      {"  demand: .nan\n", "farm_controller.demand", "nan"},
      {"  demand: {type: constant, value: .nan}\n", "farm_controller.demand.value", "nan"},
      {"  demand: {type: steps, initial: 1.0e6, times_s: [100], values: [-2.0e6]}\n",
       "farm_controller.demand.values[0]", "-2"},
      {"  demand: {type: steps, initial: .nan, times_s: [100], values: [2.0e6]}\n",
       "farm_controller.demand.initial", "nan"},
      {health + "6\n      states: [{from_s: 600, thrust_limit_n: 4.5e5}]\n",
       "farm_controller.health[0].turbine", "unknown turbine 6"},
      {health + "1\n      states: [{from_s: 600, thrust_limit_n: 0}]\n",
       "farm_controller.health[0].states[0].thrust_limit_n", "> 0"},
      {health + "1\n      states: [{from_s: 600, thrust_limit_n: -4.5e5}]\n",
       "farm_controller.health[0].states[0].thrust_limit_n", "> 0"},
      {health + "1\n      states: [{from_s: 600, thrust_limit_n: .nan}]\n",
       "farm_controller.health[0].states[0].thrust_limit_n", "> 0"},
      {health + "2\n      states:\n        - {from_s: 600, until_s: 900, thrust_limit_n: 4.5e5}\n"
                "        - {from_s: 800, thrust_limit_n: 4.0e5}\n",
       "farm_controller.health[0].states[1].from_s", "overlaps"},
      {health + "2\n      states:\n        - {from_s: 600, thrust_limit_n: 4.5e5}\n"
                "        - {from_s: 600, thrust_limit_n: 4.0e5}\n",
       "farm_controller.health[0].states[1].from_s", "overlaps"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto file = write_file(scratch_dir() / ("bad" + std::to_string(i) + ".yaml"),
                                 "farm_controller:\n" + cases[i].body);
    try {
      load_dispatch_config(file, kRow);
      ADD_FAILURE() << "no error for\n" << cases[i].body;
    } catch (const farm::core::ConfigError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.file(), file.string()) << cases[i].body;
      EXPECT_EQ(e.where(), cases[i].where) << cases[i].body;
      EXPECT_EQ(what.rfind(file.string() + ": " + cases[i].where + ": ", 0), 0u) << what;
      EXPECT_NE(what.find(cases[i].says), std::string::npos) << what;
    }
  }
}

// FarmController from the row block (with redistribution on): the demand latches P_av(t0), the
// health schedule's limit goes out with the references from 600 s, the period is M dt.
TEST(DispatchFarmController, ComposesDemandHealthAndDispatch) {
  std::string yaml = kRowBlock;
  yaml.replace(yaml.find("redistribution: false"), 21, "redistribution: true");
  auto c = load_dispatch_config(write_file(scratch_dir() / "s.yaml", yaml), kRow);
  FarmController fc({c, std::vector<double>(5, 10.0e6), 0.05});
  EXPECT_EQ(fc.dispatch_period_s(), 1.0);
  EXPECT_TRUE(fc.is_dispatch_step(40));
  EXPECT_FALSE(fc.is_dispatch_step(41));
  const auto statuses = [](long k) {
    std::vector<TurbineStatus> s;
    for (double p : {8.0e6, 5.0e6, 5.5e6, 6.0e6, 6.5e6}) {
      s.push_back({p, p, TurbineMode::kPowerTracking, k, true});
    }
    return s;
  };
  const auto o0 = fc.step({0, statuses(0), std::nullopt});
  EXPECT_TRUE(o0.demand.latched);
  EXPECT_EQ(o0.demand.available_at_start_w, 31.0e6);
  EXPECT_EQ(o0.dispatch.demand_w, 0.70 * 31.0e6);  // r(0) = 0
  EXPECT_EQ(o0.dispatch.turbines[0].thrust_limit_n, std::numeric_limits<double>::infinity());
  for (const auto& t : o0.dispatch.turbines) EXPECT_NEAR(t.share_w, 0.7 * 31.0e6 / 5, 1.0);
  const long k600 = 12000;  // 600 s at 0.05 s
  const auto o1 = fc.step({k600, statuses(k600), std::nullopt});
  EXPECT_EQ(o1.t_s, 600.0);
  EXPECT_EQ(o1.dispatch.turbines[0].thrust_limit_n, 450.0e3);
  EXPECT_EQ(o1.dispatch.turbines[1].thrust_limit_n, std::numeric_limits<double>::infinity());
  EXPECT_EQ(o1.health.state_index[0], 0);
  // Rated powers must match the turbines.
  EXPECT_THROW(FarmController({c, std::vector<double>(4, 10.0e6), 0.05}), std::invalid_argument);
  EXPECT_THROW(FarmController({c, std::vector<double>(5, 10.0e6), 0.0}), std::invalid_argument);
}
