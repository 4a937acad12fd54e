// TurbineMetrics' thrust-limit figures: the time above 1.02 F_ref over the run, and, for each
// value the limit takes, the peak F / F_ref and the time above 1.02 F_ref from the first step
// within 2 % of the limit on (the descent to a new limit does not count against the loop).
#include <gtest/gtest.h>

#include <limits>

#include "recorder/results/summary.h"

using namespace farm;

namespace {
void add(sim::TurbineMetrics& m, double thrust_n, double limit_n) {
  m.add(1e6, thrust_n, thrust_n, 1e8, 0.0, 9.0, 9.0, limit_n);
}
}  // namespace

TEST(TurbineMetrics, PeakAndTimeAboveCountFromTheBandOnForEachLimit) {
  sim::TurbineMetrics m(1.0);
  for (double f : {150.0, 140.0, 130.0}) add(m, f, 100.0);  // descending to the limit
  for (double f : {95.0, 103.0, 103.0, 101.0}) add(m, f, 100.0);
  for (double f : {90.0, 85.0}) add(m, f, 80.0);  // a lower limit: a new descent
  for (double f : {80.0, 82.0}) add(m, f, 80.0);
  const auto j = m.json(11.0);
  EXPECT_DOUBLE_EQ(j["time_above_limit_s"].get<double>(), 3.0 + 2.0 + 2.0 + 1.0);
  EXPECT_DOUBLE_EQ(j["time_above_limit_after_band_s"].get<double>(), 2.0 + 1.0);  // 103, 103; 82
  EXPECT_DOUBLE_EQ(j["thrust_peak_after_band"].get<double>(), 1.03);
}

TEST(TurbineMetrics, NoLimitOrNeverInTheBandGivesNull) {
  sim::TurbineMetrics none(1.0);
  add(none, 500.0, std::numeric_limits<double>::infinity());
  EXPECT_TRUE(none.json(1.0)["thrust_peak_after_band"].is_null());
  sim::TurbineMetrics above(1.0);
  for (int k = 0; k < 5; ++k) add(above, 200.0, 100.0);
  const auto j = above.json(5.0);
  EXPECT_TRUE(j["thrust_peak_after_band"].is_null());
  EXPECT_DOUBLE_EQ(j["time_above_limit_after_band_s"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["time_above_limit_s"].get<double>(), 5.0);
}
