// The references a relaying farm controller sends (FarmControllerNode::relayed_reference): each
// holds for as long as the scenario's signals keep its values, bit for bit, within the cap and
// the run, and the segments of a run tile its steps 1..N with, at every step, exactly the values
// the per-step relay (FarmControllerNode::step) gives.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "farm_controller/node/farm_controller_node.h"
#include "paths.h"
#include "scenario/farm_scenario.h"

using namespace farm;

namespace {

// T1 of the row: 10 MW until 300 s (step 6000), then 4 MW; no thrust limit until 600 s (step
// 12000), then 450 kN. 900 s: 18000 steps.
sim::FarmScenario row() {
  return sim::load_farm_scenario(test::config("scenarios/farm_row5_derate_upstream.yaml"));
}

TEST(RelayedReference, HoldsWhileTheSignalsKeepTheirValues) {
  const auto s = row();
  ASSERT_EQ(s.steps, 18000);
  sim::FarmControllerNode fc(s);
  const auto first = fc.relayed_reference(0, 1, 256, s.steps);
  EXPECT_EQ(first.turbine_id, 1);
  EXPECT_EQ(first.effective_step, 1);
  EXPECT_EQ(first.step, 0);
  EXPECT_EQ(first.hold_steps, 256u) << "capped";
  EXPECT_EQ(first.power_reference_w, 10.0e6);

  const auto before = fc.relayed_reference(0, 5900, 256, s.steps);
  EXPECT_EQ(before.hold_steps, 100u) << "ends where the derating starts";
  const auto derated = fc.relayed_reference(0, 6000, 256, s.steps);
  EXPECT_EQ(derated.power_reference_w, 4.0e6);
  EXPECT_EQ(derated.hold_steps, 256u);

  const auto unlimited = fc.relayed_reference(0, 11990, 256, s.steps);
  EXPECT_EQ(unlimited.hold_steps, 10u) << "ends where the thrust limit starts";
  EXPECT_TRUE(std::isinf(unlimited.thrust_limit_n));
  EXPECT_EQ(fc.relayed_reference(0, 12000, 256, s.steps).thrust_limit_n, 450.0e3);

  EXPECT_EQ(fc.relayed_reference(0, 17900, 256, s.steps).hold_steps, 101u)
      << "through the run's last step, not past it";
  EXPECT_EQ(fc.relayed_reference(0, 18000, 256, s.steps).hold_steps, 1u);
  EXPECT_EQ(fc.relayed_reference(2, 1, 100000, s.steps).hold_steps, 18000u)
      << "a turbine whose references never change: one reference for the run";
}

TEST(RelayedReference, SegmentsTileTheRunWithThePerStepValues) {
  const auto s = row();
  sim::FarmControllerNode fc(s);
  for (std::size_t i = 0; i < s.farm.turbines.size(); ++i) {
    long next = 1;
    std::size_t segments = 0;
    while (next <= s.steps) {
      const auto r = fc.relayed_reference(i, next, 256, s.steps);
      ASSERT_EQ(r.effective_step, next);
      ASSERT_GE(r.hold_steps, 1u);
      for (long j = next; j < next + static_cast<long>(r.hold_steps); ++j) {
        const auto per_step = fc.step(j - 1, {}).references[i];  // effective j
        ASSERT_EQ(per_step.effective_step, j);
        ASSERT_EQ(std::bit_cast<std::uint64_t>(per_step.power_reference_w),
                  std::bit_cast<std::uint64_t>(r.power_reference_w))
            << "turbine index " << i << " step " << j;
        ASSERT_EQ(std::bit_cast<std::uint64_t>(per_step.thrust_limit_n),
                  std::bit_cast<std::uint64_t>(r.thrust_limit_n))
            << "turbine index " << i << " step " << j;
      }
      next += static_cast<long>(r.hold_steps);
      ++segments;
    }
    EXPECT_EQ(next, s.steps + 1) << "the segments end with the run";
    // 18000 steps at most 256 at a time: 71 segments; T1 changes at steps 6000 and 12000, and
    // its three spans of 5999, 6000 and 6001 steps take 24 each.
    EXPECT_EQ(segments, i == 0 ? 72u : 71u) << "turbine index " << i;
  }
}

}  // namespace
