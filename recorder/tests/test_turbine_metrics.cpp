// TurbineMetrics' thrust-limit figures: the time above 1.02 F_ref over the run, and, for each
// value the limit takes, the peak F / F_ref and the time above 1.02 F_ref from the first step
// within 2 % of the limit on (the descent to a new limit does not count against the loop).
// The rainflow count (ASTM E1049, three-point method) and the damage-equivalent load, against
// hand-counted cycles of a signal with a half-cycle residue.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <vector>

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

namespace {
// Rainflow result as range -> total count.
std::map<double, double> histogram(const std::vector<sim::RainflowCycle>& cycles) {
  std::map<double, double> h;
  for (const auto& c : cycles) h[c.range] += c.count;
  return h;
}

// The load history of ASTM E1049-85 (2017), Fig. 6 (rainflow counting).
const std::vector<double> kAstmSignal = {-2, 1, -3, 5, -1, 3, -4, 4, -2};
}  // namespace

// The three-point method by hand on -2, 1, -3, 5, -1, 3, -4, 4, -2 (S: the starting point,
// X the most recent range, Y the one before it; Y counts half when it contains S):
//   -2 1 -3:      X = 4 >= Y = 3, Y holds S:  half 3,  drop -2 (S = 1)
//   1 -3 5:       X = 8 >= Y = 4, Y holds S:  half 4,  drop 1  (S = -3)
//   -3 5 -1 3:    X = 4 <  Y = 6
//   -3 5 -1 3 -4: X = 7 >= Y = 4:             full 4,  drop -1 and 3
//   -3 5 -4:      X = 9 >= Y = 8, Y holds S:  half 8,  drop -3 (S = 5)
//   5 -4 4 -2:    X = 8 < Y = 9, X = 6 < Y = 8; end of data
//   residue 5 -4 4 -2: half 9, half 8, half 6.
// Totals (ASTM's table): range 3: 0.5, 4: 1.5, 6: 0.5, 8: 1.0, 9: 0.5.
TEST(Rainflow, AstmExampleCountsHalfCyclesAsHalves) {
  const auto cycles = sim::rainflow(kAstmSignal);
  ASSERT_EQ(cycles.size(), 7u);
  const std::map<double, double> expected = {{3, 0.5}, {4, 1.5}, {6, 0.5}, {8, 1.0}, {9, 0.5}};
  EXPECT_EQ(histogram(cycles), expected);
  double half = 0, full = 0;
  for (const auto& c : cycles) (c.count == 0.5 ? half : full) += 1;
  EXPECT_EQ(half, 6);
  EXPECT_EQ(full, 1);
}

// Samples between the turning points and repeated values change nothing.
TEST(Rainflow, OnlyTurningPointsCount) {
  const std::vector<double> dense = {-2, -1, 0,  1, 1, 0,  -3, 0, 2, 5,
                                     5,  1,  -1, 3, 0, -4, 4,  4, 0, -2};
  EXPECT_EQ(histogram(sim::rainflow(dense)), histogram(sim::rainflow(kAstmSignal)));
  // One rise and fall: two half cycles of the same range, nothing else.
  EXPECT_EQ(histogram(sim::rainflow({0, 1, 2, 1, 0})), (std::map<double, double>{{2, 1.0}}));
}

// DEL = (sum n_i S_i^m / N_eq)^(1/m), m = 4, on the ASTM history:
//   sum n S^4 = 0.5 3^4 + 1.5 4^4 + 0.5 6^4 + 1.0 8^4 + 0.5 9^4
//             = 40.5 + 384 + 648 + 4096 + 3280.5 = 8449,
// N_eq = 10: DEL = 844.9^(1/4) = 5.391397. Counting the six half cycles as full ones would give
// (16642 / 10)^(1/4) = 6.387; only the three dropped from the start, 5.715; only the residue's,
// 6.163.
TEST(Rainflow, DamageEquivalentLoadOfTheAstmHistory) {
  const double del = sim::damage_equivalent_load(kAstmSignal, 4.0, 10.0);
  EXPECT_NEAR(del, std::pow(844.9, 0.25), 1e-12);
  EXPECT_NEAR(del, 5.391397, 1e-6);
  // The summary's tower-base DEL: the same count on the recorded moment, N_eq = the duration.
  sim::TurbineMetrics m(1.0);
  for (double x : kAstmSignal)
    m.add(1e6, 1e5, 1e5, 1e3 * x, 0.0, 9.0, 9.0, std::numeric_limits<double>::infinity());
  EXPECT_NEAR(m.json(10.0)["tower_base_DEL_kNm"].get<double>(), del, 1e-9);
  EXPECT_EQ(m.json(10.0)["tower_base_DEL_wohler_exponent"].get<double>(), 4.0);
}
