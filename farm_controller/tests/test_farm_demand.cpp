// FarmDemand: every kind of demand, from YAML through the config loader, and its load-time errors.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/config/config_error.h"
#include "farm_controller/dispatch/dispatch_config.h"
#include "farm_controller/dispatch/farm_demand.h"
#include "sim_farm.h"

using namespace farm::farmctl;
using farm::farmctl::testing::scratch_dir;
using farm::farmctl::testing::write_file;

namespace {

const std::vector<int> kIds = {1, 2, 3};

DispatchConfig load(const std::string& demand_yaml) {
  const auto file = write_file(scratch_dir() / "scenario.yaml",
                               "farm_controller:\n  demand: " + demand_yaml + "\n");
  return load_dispatch_config(file, kIds);
}

double at(const DispatchConfig& c, double t_s, double available_w = 0, bool all = true) {
  FarmDemand d(c.demand);
  return d.step({t_s, available_w, all}).demand_w;
}

// The ConfigError's key path for a demand given as YAML.
std::string error_where(const std::string& demand_yaml) {
  try {
    load(demand_yaml);
  } catch (const farm::core::ConfigError& e) {
    return e.where();
  }
  return "(no error)";
}

}  // namespace

TEST(FarmDemand, SignalKindsFromYaml) {
  EXPECT_EQ(at(load("30.0e6"), 100.0), 30.0e6);
  EXPECT_EQ(at(load("{type: constant, value: 12.0e6}"), 5.0), 12.0e6);
  const auto steps =
      load("{type: steps, initial: 10.0e6, times_s: [100, 200], values: [20.0e6, 15.0e6]}");
  EXPECT_EQ(steps.demand_type, "steps");
  EXPECT_EQ(at(steps, 99.0), 10.0e6);
  EXPECT_EQ(at(steps, 100.0), 20.0e6);
  EXPECT_EQ(at(steps, 250.0), 15.0e6);
  const auto ramps = load("{type: ramps, times_s: [0, 100], values: [10.0e6, 20.0e6]}");
  EXPECT_DOUBLE_EQ(at(ramps, 50.0), 15.0e6);
  write_file(scratch_dir() / "demand.csv", "time_s,p_w\n0,1.0e6\n10,3.0e6\n");
  const auto file = write_file(scratch_dir() / "scenario.yaml",
                               "farm_controller:\n  demand: {type: csv, file: demand.csv, "
                               "column: p_w, scale: 2}\n");
  const auto csv = load_dispatch_config(file, kIds);
  EXPECT_DOUBLE_EQ(at(csv, 5.0), 4.0e6);
  // The regulation signal scaled: base + amplitude r(t); the AGC file starts at r(0) = 0.
  const auto agc = load("{type: agc, base: 20.0e6, amplitude: 2.0e6}");
  EXPECT_EQ(at(agc, 0.0), 20.0e6);
  EXPECT_DOUBLE_EQ(at(agc, 2.0), 20.0e6 + 2.0e6 * 0.056168505516549651);
}

TEST(FarmDemand, AsMuchAsAvailableIsTheSumOfEstimates) {
  const auto c = load("{type: available}");
  EXPECT_EQ(c.demand.kind, FarmDemand::Kind::kAvailable);
  FarmDemand d(c.demand);
  EXPECT_EQ(d.step({0.0, 31.0e6, true}).demand_w, 31.0e6);
  EXPECT_EQ(d.step({1.0, 28.0e6, false}).demand_w, 28.0e6);  // follows the estimates
  // A bad availability counts as none, and is counted.
  EXPECT_EQ(d.step({2.0, std::numeric_limits<double>::quiet_NaN(), true}).demand_w, 0.0);
  EXPECT_EQ(d.state().rejected_inputs, 1);
}

TEST(FarmDemand, FractionOfAvailableLatchesTheStartAvailability) {
  const auto c =
      load("{type: fraction_of_available, base_fraction: 0.70, amplitude_fraction: 0.05}");
  FarmDemand d(c.demand);
  // Until every turbine reports, the current sum is used and nothing is latched.
  auto o = d.step({0.0, 20.0e6, false});
  EXPECT_FALSE(o.latched);
  EXPECT_EQ(o.demand_w, 0.70 * 20.0e6);  // r(0) = 0
  o = d.step({2.0, 31.0e6, true});
  EXPECT_TRUE(o.latched);
  EXPECT_EQ(o.available_at_start_w, 31.0e6);
  EXPECT_DOUBLE_EQ(o.demand_w, 0.70 * 31.0e6 + 0.05 * 31.0e6 * 0.056168505516549651);
  EXPECT_DOUBLE_EQ(o.regulation, 0.056168505516549651);
  // Later changes of the availability do not move the base.
  o = d.step({2.0, 40.0e6, true});
  EXPECT_EQ(o.available_at_start_w, 31.0e6);
  EXPECT_DOUBLE_EQ(o.demand_w, 0.70 * 31.0e6 + 0.05 * 31.0e6 * 0.056168505516549651);
  // A regulation signal of our own.
  const auto own = load(
      "{type: fraction_of_available, base_fraction: 0.5, amplitude_fraction: 0.1, "
      "regulation: {type: steps, initial: 0, times_s: [10], values: [-1]}}");
  FarmDemand d2(own.demand);
  EXPECT_DOUBLE_EQ(d2.step({20.0, 10.0e6, true}).demand_w, 0.4 * 10.0e6);
}

TEST(FarmDemand, RejectsInvalidParameters) {
  FarmDemand::Parameters p;
  EXPECT_THROW(FarmDemand{p}, std::invalid_argument);  // kSignal without a signal
  p.kind = FarmDemand::Kind::kFractionOfAvailable;
  p.base_fraction = 0.7;
  EXPECT_THROW(FarmDemand{p}, std::invalid_argument);  // no r(t)
  p.regulation = farm::core::make_constant(0.0);
  p.amplitude_fraction = -0.1;
  EXPECT_THROW(FarmDemand{p}, std::invalid_argument);
}

TEST(FarmDemand, NegativeOrInvalidDemandIsAConfigErrorNamingTheKey) {
  EXPECT_EQ(error_where("-5.0e6"), "farm_controller.demand");
  EXPECT_EQ(error_where(".nan"), "farm_controller.demand");
  EXPECT_EQ(error_where("{type: constant, value: -1}"), "farm_controller.demand.value");
  EXPECT_EQ(error_where("{type: steps, initial: 1.0e6, times_s: [1, 2], values: [2.0e6, -1]}"),
            "farm_controller.demand.values[1]");
  EXPECT_EQ(error_where("{type: ramps, times_s: [0, 1], values: [.nan, 1]}"),
            "farm_controller.demand.values[0]");
  EXPECT_EQ(error_where("{type: agc, base: 1.0e6, amplitude: 2.0e6}"),
            "farm_controller.demand.base");  // r reaches -0.93: base + amplitude r < 0
  EXPECT_EQ(error_where("{type: availble}"), "farm_controller.demand.type");
  EXPECT_EQ(error_where("{type: available, fraction: 1}"), "farm_controller.demand.fraction");
  EXPECT_EQ(
      error_where("{type: fraction_of_available, base_fraction: 0.1, amplitude_fraction: 0.2}"),
      "farm_controller.demand.amplitude_fraction");
  EXPECT_EQ(error_where("{type: fraction_of_available, amplitude_fraction: 0.05}"),
            "farm_controller.demand.base_fraction");
  write_file(scratch_dir() / "neg.csv", "time_s,p_w\n0,1.0e6\n10,-3.0e6\n");
  const auto file =
      write_file(scratch_dir() / "scenario.yaml",
                 "farm_controller:\n  demand: {type: csv, file: neg.csv, column: p_w}\n");
  try {
    load_dispatch_config(file, kIds);
    FAIL() << "no error";
  } catch (const farm::core::ConfigError& e) {
    EXPECT_EQ(e.where(), "farm_controller.demand.file");
    EXPECT_NE(std::string(e.what()).find("t = 10 s"), std::string::npos) << e.what();
  }
}
