// The scenario's facts every role derives alone (scenario/farm_references.h): the reference
// period, the references in force at step 0, the turbine ids and the scenario hash.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "paths.h"
#include "scenario/farm_references.h"
#include "scenario/farm_scenario.h"

using namespace farm;

namespace {

TEST(FarmReferences, ReferencePeriodIsTheDispatchPeriodOrOne) {
  const auto relay = sim::load_farm_scenario(test::config("scenarios/farm_row3_quick.yaml"));
  ASSERT_FALSE(relay.farm_controller);
  EXPECT_EQ(sim::reference_period_steps(relay), 1);
  const auto dispatch =
      sim::load_farm_scenario(test::config("scenarios/farm_grid3x3_two_damaged.yaml"));
  ASSERT_TRUE(dispatch.farm_controller);
  EXPECT_EQ(sim::reference_period_steps(dispatch), dispatch.farm_controller->period_steps);
  EXPECT_EQ(sim::reference_period_steps(dispatch), 20);
}

TEST(FarmReferences, StartReferencesAreTheScenarioSignalsAtZeroWhenRelaying) {
  const auto s = sim::load_farm_scenario(test::config("scenarios/farm_row5_derate_upstream.yaml"));
  const auto start = sim::start_references(s);
  ASSERT_EQ(start.size(), s.farm.turbines.size());
  for (std::size_t i = 0; i < start.size(); ++i) {
    EXPECT_EQ(start[i].power_w, s.references[i].power_w->at(0.0));
    EXPECT_EQ(start[i].thrust_limit_n, sim::thrust_limit_at(s.references[i], 0, 0.0));
  }
  // T1 is derated and limited later in the run, not at step 0.
  EXPECT_EQ(start[0].power_w, 10.0e6);
  EXPECT_EQ(start[0].thrust_limit_n, std::numeric_limits<double>::infinity());
}

TEST(FarmReferences, StartReferencesAreGreedyUnderTheHealthLimitWhenDispatching) {
  const auto s = sim::load_farm_scenario(test::config("scenarios/farm_grid3x3_two_damaged.yaml"));
  const auto start = sim::start_references(s);
  ASSERT_EQ(start.size(), s.farm.turbines.size());
  for (std::size_t i = 0; i < start.size(); ++i)
    EXPECT_EQ(start[i].power_w, s.farm.turbines[i].type->dynamics->generator.rated_power_w);
}

TEST(FarmReferences, TurbineIdsAndHashDescribeTheScenario) {
  const auto a = sim::load_farm_scenario(test::config("scenarios/farm_row3_quick.yaml"));
  const auto b = sim::load_farm_scenario(test::config("scenarios/farm_row5_derate_upstream.yaml"));
  const auto ids = sim::turbine_ids(a);
  ASSERT_EQ(ids.size(), a.farm.turbines.size());
  for (std::size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(ids[i], a.farm.turbines[i].id);
  EXPECT_EQ(
      sim::scenario_hash(a),
      sim::scenario_hash(sim::load_farm_scenario(test::config("scenarios/farm_row3_quick.yaml"))));
  EXPECT_NE(sim::scenario_hash(a), sim::scenario_hash(b));
  EXPECT_EQ(sim::control_step_ns(a), std::llround(a.control_step_s * 1e9));
}

}  // namespace
