// PJM performance score (Manual 12 definitions, pjm_score.h) and the farm metrics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/signals/signal.h"
#include "farm_controller/dispatch/farm_metrics.h"
#include "farm_controller/dispatch/pjm_score.h"

using namespace farm::farmctl;

namespace {

// The 40 min AGC test signal r(t), sampled every dt, as a farm demand 20 MW + 1.5 MW r(t).
std::vector<double> agc_demand(double dt, double duration_s = 2400.0) {
  auto s = farm::core::read_csv_series(farm::core::default_agc_signal_path(), "time_s", "r");
  const auto r =
      farm::core::make_time_series(s.times_s, s.values, farm::core::Interpolation::kLinear);
  std::vector<double> v;
  for (long k = 0; static_cast<double>(k) * dt <= duration_s; ++k) {
    v.push_back(20.0e6 + 1.5e6 * r->at(static_cast<double>(k) * dt));
  }
  return v;
}

// Uniform double in [0, 1) from the top 53 bits of one raw 64-bit draw (same on every platform).
double unit(std::mt19937_64& g) {
  return static_cast<double>(g() >> 11) * 0x1.0p-53;
}

// A fast, RegD-like signal: a new random level every 10 s (2 s samples), around 20 MW.
std::vector<double> fast_demand(std::size_t samples) {
  std::mt19937_64 g(42);
  std::vector<double> v(samples);
  double level = 0;
  for (std::size_t k = 0; k < samples; ++k) {
    if (k % 5 == 0) level = 2.0 * unit(g) - 1.0;
    v[k] = 20.0e6 + 1.5e6 * level;
  }
  return v;
}

std::vector<double> delayed(const std::vector<double>& v, std::size_t samples) {
  std::vector<double> out(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) out[k] = v[k < samples ? 0 : k - samples];
  return out;
}

}  // namespace

TEST(PjmScore, PerfectFollowerScoresOneOnEachComponent) {
  const auto reg = agc_demand(2.0);
  const auto s = compute_pjm_score(reg, reg, 2.0);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->accuracy, 1.0, 1e-12);
  EXPECT_EQ(s->delay, 1.0);
  EXPECT_EQ(s->precision, 1.0);
  EXPECT_NEAR(s->composite, 1.0, 1e-12);
  EXPECT_EQ(s->mean_delay_s, 0.0);
  EXPECT_EQ(s->instants, 241 - 60);  // 40 min at 10 s: 241 samples, full windows only
  EXPECT_TRUE(s->passed);
}

TEST(PjmScore, DelayedFollowerHasTheDelayScoreOfItsDelay) {
  // Manual 12 selection (max of correlation + delay) on a fast signal: the delayed follower's
  // correlation peaks sharply at its delay, so delta* is the delay.
  const auto reg = fast_demand(1201);
  for (std::size_t delay_samples : {30u, 60u}) {  // 60 s and 120 s at 2 s
    const double delay_s = 2.0 * static_cast<double>(delay_samples);
    const auto s = compute_pjm_score(reg, delayed(reg, delay_samples), 2.0);
    ASSERT_TRUE(s.has_value());
    EXPECT_NEAR(s->delay, (300.0 - delay_s) / 300.0, 1e-12) << delay_s;
    EXPECT_NEAR(s->mean_delay_s, delay_s, 1e-9);
    EXPECT_NEAR(s->accuracy, 1.0, 1e-9);
  }
  // On the slow AGC signal the combined criterion prefers a shorter delay with a slightly lower
  // correlation (that is the manual's rule); the max-correlation selection finds the delay.
  const auto agc = agc_demand(2.0);
  PjmParameters by_correlation;
  by_correlation.selection = DelaySelection::kMaxCorrelation;
  const auto s = compute_pjm_score(agc, delayed(agc, 30), 2.0, by_correlation);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->delay, 0.8, 1e-12);
  const auto manual = compute_pjm_score(agc, delayed(agc, 30), 2.0);
  EXPECT_GE(manual->delay, 0.8);
  // The 10 s latency allowance of Manual 12 sec. 4.5.6 (optional): a 60 s delay scores 50/60.
  PjmParameters allowance = by_correlation;
  allowance.latency_allowance_s = 10.0;
  EXPECT_NEAR(compute_pjm_score(agc, delayed(agc, 30), 2.0, allowance)->delay, 250.0 / 300.0,
              1e-12);
}

TEST(PjmScore, NoiseScoresLow) {
  const auto reg = agc_demand(2.0);
  std::mt19937_64 g(7);
  std::vector<double> noise(reg.size());
  for (auto& v : noise) v = 20.0e6 + 1.5e6 * (2.0 * unit(g) - 1.0);
  const auto s = compute_pjm_score(reg, noise, 2.0);
  ASSERT_TRUE(s.has_value());
  EXPECT_LT(s->accuracy, 0.35);
  EXPECT_LT(s->composite, 0.75);
  EXPECT_FALSE(s->passed);
  // On the normalised signal itself (precision relative to mean |r|) noise scores lower still.
  std::vector<double> r(reg.size()), n(reg.size());
  for (std::size_t k = 0; k < reg.size(); ++k) {
    r[k] = (reg[k] - 20.0e6) / 1.5e6;
    n[k] = 2.0 * unit(g) - 1.0;
  }
  const auto sr = compute_pjm_score(r, n, 2.0);
  EXPECT_LT(sr->precision, 0.2);
  EXPECT_LT(sr->composite, 0.5);
}

TEST(PjmScore, FlatRegulationWindowsUseSlopes) {
  std::vector<double> reg(121, 5.0e6), ramp(121);
  for (std::size_t k = 0; k < ramp.size(); ++k) ramp[k] = 5.0e6 + 1.0e3 * static_cast<double>(k);
  const auto same = compute_pjm_score(reg, reg, 10.0);
  ASSERT_TRUE(same.has_value());
  EXPECT_EQ(same->accuracy, 1.0);
  EXPECT_EQ(same->composite, 1.0);
  const auto drift = compute_pjm_score(reg, ramp, 10.0);
  // 1 kW per 10 s over 5 min = 30 kW rise, relative to 5 MW: correlation 1 - 0.006.
  EXPECT_NEAR(drift->accuracy, 1.0 - 30.0e3 / 5.0e6, 1e-9);
}

TEST(PjmScore, RejectsInvalidSeriesAndNeedsTenMinutes) {
  const auto reg = agc_demand(2.0);
  auto bad = reg;
  bad[10] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(compute_pjm_score(reg, bad, 2.0), std::invalid_argument);
  EXPECT_THROW(compute_pjm_score(reg, std::vector<double>(reg.size() - 1), 2.0),
               std::invalid_argument);
  EXPECT_THROW(compute_pjm_score(reg, reg, 3.0), std::invalid_argument);  // 3 s: not a divisor
  EXPECT_THROW(compute_pjm_score(reg, reg, 0.0), std::invalid_argument);
  EXPECT_THROW(compute_pjm_score(std::vector<double>(400, 0.0), std::vector<double>(400), 2.0),
               std::invalid_argument);
  // 60 samples at 10 s (590 s) are one short of one scoring instant; 61 (600 s) give one.
  const std::vector<double> short_reg(reg.begin(), reg.begin() + 296);
  EXPECT_FALSE(compute_pjm_score(short_reg, short_reg, 2.0).has_value());
  const std::vector<double> enough(reg.begin(), reg.begin() + 301);
  EXPECT_EQ(compute_pjm_score(enough, enough, 2.0)->instants, 1);
}

TEST(PjmFarmMetrics, EnergiesErrorsAndRedistribution) {
  FarmSeries s;
  s.sample_period_s = 1.0;
  for (int k = 0; k < 3600; ++k) {
    s.demand_w.push_back(20.0e6);
    s.power_w.push_back(k < 1800 ? 19.0e6 : 21.0e6);
    s.redistributed_w.push_back(k < 1800 ? 0.0 : 2.0e6);
  }
  const auto m = compute_farm_metrics(s);
  EXPECT_NEAR(m.demand_energy_mwh, 20.0, 1e-9);
  EXPECT_NEAR(m.energy_mwh, 20.0, 1e-9);
  EXPECT_NEAR(m.power_rmse_mw, 1.0, 1e-12);
  EXPECT_NEAR(m.max_abs_error_mw, 1.0, 1e-12);
  EXPECT_NEAR(m.redistributed_energy_mwh, 1.0, 1e-9);
  EXPECT_EQ(m.samples, 3600);
  ASSERT_TRUE(m.pjm_score.has_value());
  EXPECT_NEAR(m.pjm_score->precision, 0.95, 1e-9);
  // from_s skips the first half.
  FarmMetricsOptions o;
  o.from_s = 1800.0;
  const auto late = compute_farm_metrics(s, o);
  EXPECT_NEAR(late.energy_mwh, 10.5, 1e-9);
  EXPECT_EQ(late.samples, 1800);
  // Too short for a score: none, not an error; invalid series: errors.
  s.demand_w.resize(100);
  s.power_w.resize(100);
  s.redistributed_w.clear();
  EXPECT_FALSE(compute_farm_metrics(s).pjm_score.has_value());
  s.power_w[3] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(compute_farm_metrics(s), std::invalid_argument);
  s.power_w.resize(99);
  EXPECT_THROW(compute_farm_metrics(s), std::invalid_argument);
}

// The accumulator computes, sample by sample, what the batch formulas give on the whole series,
// bit for bit, while it holds only the 10 s grid of the PJM score.
TEST(PjmFarmMetrics, AccumulatedAsTheRunGoesEqualsTheWholeSeriesAndHoldsOnlyTheGrid) {
  const double dt = 0.05, from_s = 60.0;
  const long n = 72000;  // 3600 s
  std::mt19937_64 rng(20261224);
  std::normal_distribution<double> noise(0.0, 0.3e6);
  std::vector<double> demand, power, redistributed;
  FarmMetricsAccumulator acc(dt, {from_s, {}});
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt;
    demand.push_back(20e6 + 3e6 * std::sin(2 * std::numbers::pi * t / 400.0));
    power.push_back(demand.back() + noise(rng));
    redistributed.push_back(k % 7 == 0 ? 1e6 : 0.0);
    acc.add(demand.back(), power.back(), redistributed.back());
  }
  const long first = 1200;  // 60 s / 0.05 s
  EXPECT_EQ(acc.held_samples(), static_cast<std::size_t>((n - first) / 200));
  const auto m = acc.metrics();
  EXPECT_EQ(m.samples, n - first);
  double demand_j = 0, sq = 0, max_abs = 0, redistributed_j = 0;
  for (long k = first; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    demand_j += demand[i] * dt;
    redistributed_j += redistributed[i] * dt;
    sq += (power[i] - demand[i]) * (power[i] - demand[i]);
    max_abs = std::max(max_abs, std::abs(power[i] - demand[i]));
  }
  EXPECT_EQ(m.demand_energy_mwh, demand_j / 3.6e9);
  EXPECT_EQ(m.redistributed_energy_mwh, redistributed_j / 3.6e9);
  EXPECT_EQ(m.power_rmse_mw, std::sqrt(sq / static_cast<double>(n - first)) / 1e6);
  EXPECT_EQ(m.max_abs_error_mw, max_abs / 1e6);
  const std::vector<double> d_late(demand.begin() + first, demand.end());
  const std::vector<double> p_late(power.begin() + first, power.end());
  const auto whole = compute_pjm_score(d_late, p_late, dt);
  ASSERT_TRUE(whole.has_value());
  ASSERT_TRUE(m.pjm_score.has_value());
  EXPECT_EQ(m.pjm_score->accuracy, whole->accuracy);
  EXPECT_EQ(m.pjm_score->delay, whole->delay);
  EXPECT_EQ(m.pjm_score->precision, whole->precision);
  EXPECT_EQ(m.pjm_score->instants, whole->instants);
  EXPECT_LT(m.pjm_score->precision, 0.995);  // the noise shows: not a trivial perfect score
  // A non-finite sample is refused with its index; the accumulator keeps what it had.
  try {
    acc.add(20e6, std::nan(""), 0.0);
    ADD_FAILURE() << "a NaN power was accumulated";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("power: sample 72000 is not finite"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(acc.metrics().samples, n - first);
}
