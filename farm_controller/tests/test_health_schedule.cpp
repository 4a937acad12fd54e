// HealthSchedule: thrust limits over time, validation, and the `health:` config block.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>

#include "core/config/config_error.h"
#include "farm_controller/dispatch/dispatch_config.h"
#include "farm_controller/dispatch/health_schedule.h"
#include "sim_farm.h"

using namespace farm::farmctl;
using farm::farmctl::testing::scratch_dir;
using farm::farmctl::testing::write_file;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string with_health(const std::string& health_yaml) {
  return "farm_controller:\n  demand: 20.0e6\n  health:\n" + health_yaml;
}

std::string error_where(const std::string& yaml) {
  try {
    load_dispatch_config(write_file(scratch_dir() / "scenario.yaml", yaml), {1, 2, 3, 4, 5});
  } catch (const farm::core::ConfigError& e) {
    return e.where();
  }
  return "(no error)";
}

}  // namespace

TEST(HealthSchedule, ThrustLimitOverTime) {
  HealthSchedule h({{{},
                     {{600.0, kInf, 450.0e3, "damaged"},
                      {900.0, 1000.0, 400.0e3, "worse"},
                      {1200.0, kInf, kInf, "repaired"}}}});
  EXPECT_EQ(h.size(), 2u);
  EXPECT_EQ(h.thrust_limit_n(0, 700.0), kInf);  // no states: healthy
  EXPECT_EQ(h.thrust_limit_n(1, 599.999), kInf);
  EXPECT_EQ(h.thrust_limit_n(1, 600.0), 450.0e3);  // from from_s on
  EXPECT_EQ(h.thrust_limit_n(1, 899.0), 450.0e3);
  EXPECT_EQ(h.thrust_limit_n(1, 900.0), 400.0e3);
  EXPECT_EQ(h.thrust_limit_n(1, 1000.0), kInf);  // until_s is exclusive: a gap
  EXPECT_EQ(h.state_index(1, 1000.0), -1);
  EXPECT_EQ(h.thrust_limit_n(1, 1300.0), kInf);
  EXPECT_EQ(h.state_index(1, 1300.0), 2);
  const auto o = h.step({650.0});
  EXPECT_EQ(o.thrust_limit_n[0], kInf);
  EXPECT_EQ(o.thrust_limit_n[1], 450.0e3);
  EXPECT_EQ(o.state_index[1], 0);
}

TEST(HealthSchedule, RejectsInvalidStates) {
  using P = HealthSchedule::Parameters;
  EXPECT_THROW(HealthSchedule(P{{{{600.0, kInf, 0.0, ""}}}}), std::invalid_argument);
  EXPECT_THROW(HealthSchedule(P{{{{600.0, kInf, -1.0, ""}}}}), std::invalid_argument);
  EXPECT_THROW(HealthSchedule(P{{{{600.0, kInf, std::nan(""), ""}}}}), std::invalid_argument);
  EXPECT_THROW(HealthSchedule(P{{{{600.0, 500.0, 1.0e5, ""}}}}), std::invalid_argument);
  EXPECT_THROW(HealthSchedule(P{{{{600.0, 800.0, 1.0e5, ""}, {700.0, kInf, 1.0e5, ""}}}}),
               std::invalid_argument);  // overlap
  EXPECT_THROW(HealthSchedule(P{{{{600.0, kInf, 1.0e5, ""}, {600.0, kInf, 2.0e5, ""}}}}),
               std::invalid_argument);  // same start
  EXPECT_NO_THROW(HealthSchedule(P{{{{600.0, 800.0, 1.0e5, ""}, {800.0, kInf, 2.0e5, ""}}}}));
}

TEST(HealthConfig, ParsesStatesPerTurbineId) {
  const auto c = load_dispatch_config(
      write_file(scratch_dir() / "scenario.yaml",
                 with_health("    - turbine: 4\n"
                             "      states:\n"
                             "        - {from_s: 600, thrust_limit_n: 450.0e3, label: damaged}\n"
                             "        - {from_s: 900, until_s: 1000, thrust_limit_n: none}\n"
                             "    - turbine: 2\n"
                             "      states: [{from_s: 0, until_s: 10, thrust_limit_n: 5.0e5}]\n")),
      {1, 2, 3, 4, 5});
  ASSERT_EQ(c.health.turbines.size(), 5u);
  EXPECT_TRUE(c.health.turbines[0].empty());
  ASSERT_EQ(c.health.turbines[3].size(), 2u);
  EXPECT_EQ(c.health.turbines[3][0].thrust_limit_n, 450.0e3);
  EXPECT_EQ(c.health.turbines[3][0].label, "damaged");
  EXPECT_EQ(c.health.turbines[3][1].thrust_limit_n, kInf);
  EXPECT_EQ(c.health.turbines[3][1].until_s, 1000.0);
  HealthSchedule h(c.health);
  EXPECT_EQ(h.thrust_limit_n(3, 600.0), 450.0e3);
  EXPECT_EQ(h.thrust_limit_n(1, 5.0), 5.0e5);
  EXPECT_EQ(h.thrust_limit_n(1, 10.0), kInf);
}

TEST(HealthConfig, ErrorsNameTheKey) {
  EXPECT_EQ(error_where(with_health("    - turbine: 7\n      states: [{from_s: 600}]\n")),
            "farm_controller.health[0].turbine");
  EXPECT_EQ(error_where(with_health(
                "    - turbine: 1\n      states: [{from_s: 600, thrust_limit_n: 0}]\n")),
            "farm_controller.health[0].states[0].thrust_limit_n");
  EXPECT_EQ(error_where(with_health(
                "    - turbine: 1\n      states: [{from_s: 600, thrust_limit_n: -4.0e5}]\n")),
            "farm_controller.health[0].states[0].thrust_limit_n");
  EXPECT_EQ(error_where(with_health("    - turbine: 1\n      states:\n"
                                    "        - {from_s: 600, until_s: 900, thrust_limit_n: 4.0e5}\n"
                                    "        - {from_s: 800, thrust_limit_n: 3.0e5}\n")),
            "farm_controller.health[0].states[1].from_s");
  EXPECT_EQ(error_where(with_health("    - turbine: 1\n      states:\n"
                                    "        - {from_s: 600, thrust_limit_n: 4.0e5}\n"
                                    "        - {from_s: 300, thrust_limit_n: 3.0e5}\n")),
            "farm_controller.health[0].states[1].from_s");
  EXPECT_EQ(
      error_where(with_health("    - turbine: 1\n      states: [{from_s: 600, until_s: 600}]\n")),
      "farm_controller.health[0].states[0].until_s");
  EXPECT_EQ(error_where(with_health("    - turbine: 1\n      states: [{from_s: 600}]\n"
                                    "    - turbine: 1\n      states: [{from_s: 900}]\n")),
            "farm_controller.health[1].turbine");
  EXPECT_EQ(error_where(with_health(
                "    - turbine: 1\n      states: [{from_s: 600, thrust_limit: 4.0e5}]\n")),
            "farm_controller.health[0].states[0].thrust_limit");
  EXPECT_EQ(error_where(with_health("    - turbine: 1\n      state: []\n")),
            "farm_controller.health[0].states");
}
