// RainflowCounter, the one-sample-at-a-time rainflow count, against the batch rainflow() on the
// same signal: the same cycles (range and count, exactly, in the same order) on hand-made
// signals — with plateaus, monotone runs and a half-cycle residue — and on random ones; and the
// DEL that TurbineMetrics accumulates from it is the batch DEL bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "recorder/results/summary.h"

using namespace farm;

namespace {

std::vector<sim::RainflowCycle> streamed(const std::vector<double>& signal) {
  std::vector<sim::RainflowCycle> cycles;
  sim::RainflowCounter counter;
  const auto take = [&cycles](const sim::RainflowCycle& c) { cycles.push_back(c); };
  for (double v : signal) counter.add(v, take);
  counter.finish(take);
  return cycles;
}

void expect_same_cycles(const std::vector<double>& signal) {
  const auto batch = sim::rainflow(signal);
  const auto stream = streamed(signal);
  ASSERT_EQ(stream.size(), batch.size());
  for (std::size_t i = 0; i < batch.size(); ++i) {
    EXPECT_EQ(stream[i].range, batch[i].range) << "cycle " << i;
    EXPECT_EQ(stream[i].count, batch[i].count) << "cycle " << i;
  }
}

}  // namespace

TEST(StreamingRainflow, AstmExampleGivesTheBatchCyclesWithItsHalfCycleResidue) {
  // ASTM E1049-85 Fig. 6: its residue is left on the stack at the end, as half cycles.
  const std::vector<double> astm = {-2, 1, -3, 5, -1, 3, -4, 4, -2};
  const auto cycles = streamed(astm);
  expect_same_cycles(astm);
  int halves = 0;
  for (const auto& c : cycles) halves += c.count == 0.5;
  EXPECT_GE(halves, 2);  // the residue is counted, as half cycles
}

TEST(StreamingRainflow, HandMadeSignalsGiveTheBatchCycles) {
  for (const std::vector<double>& s : std::vector<std::vector<double>>{
           {},
           {3.0},
           {1.0, 1.0, 1.0},                            // a plateau: no cycle
           {0.0, 1.0, 2.0, 3.0},                       // monotone: one half cycle
           {0.0, 2.0, 2.0, 1.0, 1.0, 3.0, -1.0},       // plateaus at turning points
           {0.0, 5.0, 1.0, 4.0, 2.0, 3.0},             // a converging residue: half cycles only
           {0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0},        // equal ranges: X >= Y closes them
           {0.0, 4.0, 1.0, 3.0, 0.5, 5.0, -2.0, 2.0},  // full cycles inside, residue outside
       }) {
    SCOPED_TRACE(::testing::PrintToString(s));
    expect_same_cycles(s);
  }
}

TEST(StreamingRainflow, RandomSignalsGiveTheBatchCycles) {
  std::mt19937_64 rng(20261224);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_int_distribution<int> level(-3, 3);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 1 + static_cast<std::size_t>(trial) * 37 % 3000;
    std::vector<double> s(n);
    double x = 0;
    for (auto& v : s) {
      // Half the trials on a few levels (repeats, plateaus, equal ranges), half a random walk.
      x = trial % 2 ? x + noise(rng) : static_cast<double>(level(rng));
      v = x;
    }
    SCOPED_TRACE(trial);
    expect_same_cycles(s);
  }
}

TEST(StreamingRainflow, TheStackHoldsTheResidueNotTheSignal) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  sim::RainflowCounter counter;
  long cycles = 0;
  for (int k = 0; k < 200000; ++k) counter.add(noise(rng), [&cycles](const auto&) { ++cycles; });
  EXPECT_GT(cycles, 10000);
  EXPECT_LT(counter.stack_size(), 100u);  // a stationary signal's residue is short
}

TEST(StreamingRainflow, TurbineMetricsDelIsTheBatchDelBitForBit) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 2e6);
  sim::TurbineMetrics metrics(0.05);
  std::vector<double> moment_n_m;
  double x = 5e7;
  for (int k = 0; k < 5000; ++k) {
    x += noise(rng);
    moment_n_m.push_back(x);
    metrics.add(1e6, 1e5, 1e5, x, 0.0, 9.0, 9.0, std::numeric_limits<double>::infinity());
  }
  const double duration_s = 4999 * 0.05;
  const double batch = sim::damage_equivalent_load(moment_n_m, 4.0, duration_s) * 1e-3;
  EXPECT_EQ(metrics.json(duration_s)["tower_base_DEL_kNm"].get<double>(), batch);
  EXPECT_GT(batch, 0.0);
  // json() leaves the count as it is: asking twice gives the same figure.
  EXPECT_EQ(metrics.json(duration_s)["tower_base_DEL_kNm"].get<double>(), batch);
}
