// Acceptance of the thrust loop on the real plant (one DTU 10 MW, its trimmed start, the
// controller as shipped): the transients a user meets.
//  * A limit switched on (from greedy and from derated operation), a limit lowered in steps, a
//    power-reference step while limited, in uniform wind: once the thrust is within 2 % of the
//    limit it stays at or below 1.02 F_ref (at most 2 s above in all), and the tower-base moment
//    does not ring (its swing from 30 s after that is within what +/- 2 % of the limit gives).
//    These run with no margin (the loop tracks the limit itself), the strictest case.
//  * Wind rising 7 -> 13 m/s in 1 m/s gusts of 10 s rise under a limit, with the shipped margin:
//    peak at most 1.05 F_ref and at most 5 s above 1.02 F_ref in each.
//  * The same winds in true 1 m/s steps, held: the thrust jumps with the wind (quasi-steady
//    aerodynamics) before any controller acts; nothing above that jump, at most 5 s above
//    1.02 F_ref, at most 1.05 F_ref from 5 s after each step.
//  * Model mismatch (the controller's own turbine description): a bias b of the thrust estimate
//    leaves the true thrust at F_t / b in steady state (the paper's robustness result: integral
//    action, e_ss = -T(0) x bias), which the margin covers.
//  * Turbulence (Kaimal, TI 10 %) with the shipped margin: peak at most 1.10 F_ref and at most
//    5 % of the time above 1.02 F_ref.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "farmsim/lib/simulation.h"
#include "paths.h"
#include "scratch_dir.h"

using namespace farm;

namespace {

// One DTU 10 MW under the shipped controller; the arguments are the scenario's YAML values.
sim::RunResult run(const std::string& wind, const std::string& limit, const std::string& power = "",
                   double duration_s = 300,
                   double margin = 0.0,  // negative: the controller's
                   const std::string& extra = "") {
  test::ScratchDir dir("thrust_acceptance");
  std::ostringstream y;
  y << "name: thrust_acceptance\n"
    << "turbine: " << test::config("turbines/dtu10mw.yaml").string() << "\n"
    << "controller: " << test::config("controllers/dtu10mw.yaml").string() << "\n"
    << "duration_s: " << duration_s << "\ncontrol_step_s: 0.05\nseed: 7\n"
    << "wind: " << wind << "\n";
  if (margin >= 0) y << "thrust_margin: " << margin << "\n";
  y << extra;
  y << "references:\n  thrust_limit_n: " << limit << "\n";
  if (!power.empty()) y << "  power_w: " << power << "\n";
  const auto file = dir.path() / "scenario.yaml";
  test::write_file(file, y.str());
  return sim::run_scenario(sim::load_scenario(file), sim::SeriesOutput::in_memory());
}

struct Window {
  double band_s = -1;           // first time in [from, to) at or below 1.02 F_ref; -1: never
  double peak_ratio = 0;        // max F / F_ref from then on
  double above_s = 0;           // time above 1.02 F_ref from then on
  double moment_swing_n_m = 0;  // max - min of the tower-base moment from 30 s after band_s
};

Window window(const sim::RunResult& r, double from_s, double to_s) {
  const auto& t = r.series.column("Time_s");
  const auto& f = r.series.column("RotThrust_kN");
  const auto& lim = r.series.column("ThrustLim_kN");
  const auto& m = r.series.column("TwrBsMyt_kNm");
  const double dt = t[1] - t[0];
  Window w;
  double m_lo = 1e300, m_hi = -1e300;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < from_s || t[i] >= to_s) continue;
    if (w.band_s < 0 && f[i] <= 1.02 * lim[i]) w.band_s = t[i];
    if (w.band_s < 0) continue;
    w.peak_ratio = std::max(w.peak_ratio, f[i] / lim[i]);
    if (f[i] > 1.02 * lim[i]) w.above_s += dt;
    if (t[i] >= w.band_s + 30.0) m_lo = std::min(m_lo, m[i]), m_hi = std::max(m_hi, m[i]);
  }
  if (m_hi >= m_lo) w.moment_swing_n_m = (m_hi - m_lo) * 1e3;
  return w;
}

// The tower-base moment swing that +/- 2 % of the limit gives at steady state (M = F h_hub).
double allowed_moment_swing_n_m(double limit_n) {
  static const double hub_height_m =
      core::load_turbine_config(test::config("turbines/dtu10mw.yaml")).rotor.hub_height_m;
  return 0.04 * limit_n * hub_height_m;
}

void expect_held(const sim::RunResult& r, double from_s, double to_s, double limit_n) {
  const Window w = window(r, from_s, to_s);
  ASSERT_GE(w.band_s, 0.0) << "the thrust never came within 2 % of the limit";
  EXPECT_LE(w.above_s, 2.0) << "peak " << w.peak_ratio << " F_ref";
  if (to_s - w.band_s > 60.0) {
    EXPECT_LE(w.moment_swing_n_m, allowed_moment_swing_n_m(limit_n));
  }
}

}  // namespace

class LimitSwitchedOn : public ::testing::TestWithParam<double> {};

TEST_P(LimitSwitchedOn, FromGreedyItHoldsWithoutRinging) {
  const double v = GetParam();
  const auto r = run(std::to_string(v),
                     "{type: steps, initial: 1.0e12, times_s: [100], values: "
                     "[450.0e3]}",
                     "");
  expect_held(r, 100.0, 300.0, 450e3);
}

TEST_P(LimitSwitchedOn, FromDeratedOperationItHoldsWithoutRinging) {
  const double v = GetParam();
  // Derated to about 85 % of what the wind gives; the limit is well below that point's thrust.
  const double p_ref = v < 8 ? 2.1e6 : (v < 10 ? 4.5e6 : 8.0e6);
  const double limit = v < 8 ? 380e3 : 450e3;
  const auto r =
      run(std::to_string(v),
          "{type: steps, initial: 1.0e12, times_s: [100], values: [" + std::to_string(limit) + "]}",
          std::to_string(p_ref));
  expect_held(r, 100.0, 300.0, limit);
}

INSTANTIATE_TEST_SUITE_P(Winds, LimitSwitchedOn, ::testing::Values(7.0, 9.0, 11.0));

class LimitLowered : public ::testing::TestWithParam<double> {};

TEST_P(LimitLowered, InStepsEachNewLimitHolds) {
  const auto r = run(std::to_string(GetParam()),
                     "{type: steps, initial: 500.0e3, times_s: [100, 200], values: [450.0e3, "
                     "400.0e3]}",
                     "", 300);
  expect_held(r, 0.0, 100.0, 500e3);
  expect_held(r, 100.0, 200.0, 450e3);
  expect_held(r, 200.0, 300.0, 400e3);
}

INSTANTIATE_TEST_SUITE_P(Winds, LimitLowered, ::testing::Values(9.0, 11.0));

TEST(PowerReferenceStep, DownAndUpWhileLimitedTheLimitHolds) {
  const auto r =
      run("11.0", "450.0e3",
          "{type: steps, initial: 9.0e6, times_s: [100, 200], values: [6.0e6, 9.0e6]}", 300);
  expect_held(r, 0.0, 300.0, 450e3);
  // The limit binds at both references: P_dem never goes back to P_ref.
  const auto& mode = r.series.column("Mode");
  EXPECT_EQ(*std::min_element(mode.begin(), mode.end()), 1.0);
}

TEST(WindGusts, RisingSevenToThirteenUnderALimitPeakAtMostFivePercent) {
  // 1 m/s in 10 s every 60 s, from 7 to 13 m/s.
  const auto r =
      run("{type: ramps, times_s: [0, 50, 60, 110, 120, 170, 180, 230, 240, 290, "
          "300, 350, 360], values: [7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13]}",
          "450.0e3", "", 420, -1.0);
  for (int k = 1; k < 7; ++k) {
    const Window w = window(r, 60.0 * k - 10.0, 60.0 * k + 50.0);
    ASSERT_GE(w.band_s, 0.0) << k;
    EXPECT_LE(w.peak_ratio, 1.05) << "gust " << k;
    EXPECT_LE(w.above_s, 5.0) << "gust " << k;
  }
}

TEST(WindSteps, TrueStepsSevenToThirteenUnderALimitTheJumpIsAllThereIs) {
  // A true step of 1 m/s every 60 s, held, from 7 to 13 m/s. The rotor's thrust follows the wind
  // within the step (quasi-steady aerodynamics, F ~ v^2: 1.18 to 1.22 F_ref from 0.97 F_ref here)
  // before the estimator or the loop can see it, so no causal controller keeps that sample below
  // 1.05 F_ref. What the loop owes: nothing above the jump itself, back within 2 % in at most
  // 5 s, and at most 1.05 F_ref from 5 s after the step on.
  const auto r = run(
      "{type: steps, initial: 7, times_s: [60, 120, 180, 240, 300, 360], values: [8, 9, 10, 11, "
      "12, 13]}",
      "450.0e3", "", 420, -1.0);
  const auto& t = r.series.column("Time_s");
  const auto& f = r.series.column("RotThrust_kN");
  for (int k = 1; k < 7; ++k) {
    const double step_s = 60.0 * k;
    const Window w = window(r, step_s - 10.0, step_s + 50.0);
    ASSERT_GE(w.band_s, 0.0) << k;
    EXPECT_LE(w.above_s, 5.0) << "step " << k;
    double jump = 0, later = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] >= step_s && jump == 0) jump = f[i] / 450.0;
      if (t[i] >= step_s + 5.0 && t[i] < step_s + 50.0) later = std::max(later, f[i] / 450.0);
    }
    EXPECT_GT(jump, 1.1) << "step " << k << ": the wind step itself";
    EXPECT_LE(w.peak_ratio, jump + 1e-9) << "step " << k << ": overshoot beyond the jump";
    EXPECT_LE(later, 1.05) << "step " << k;
  }
}

class Turbulence : public ::testing::TestWithParam<double> {};

TEST_P(Turbulence, TenPercentWithTheShippedMargin) {
  const auto r = run(
      "{type: turbulent, mean_m_s: " + std::to_string(GetParam()) + ", turbulence_intensity: 0.10}",
      "450.0e3", "", 600, -1.0);
  const auto& t = r.series.column("Time_s");
  const auto& f = r.series.column("RotThrust_kN");
  double peak = 0;
  long above = 0, n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < 30.0) continue;
    peak = std::max(peak, f[i] / 450.0);
    above += f[i] > 1.02 * 450.0;
    ++n;
  }
  EXPECT_LE(peak, 1.10);
  EXPECT_LE(static_cast<double>(above) / static_cast<double>(n), 0.05);
}

INSTANTIATE_TEST_SUITE_P(MeanWinds, Turbulence, ::testing::Values(9.0, 11.0, 12.0, 13.0));

namespace {
double mean_thrust_over(const sim::RunResult& r, double from_s) {
  const auto& t = r.series.column("Time_s");
  const auto& f = r.series.column("RotThrust_kN");
  double sum = 0;
  long n = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= from_s) sum += f[i], ++n;
  return sum / static_cast<double>(n) * 1e3;
}
}  // namespace

TEST(ModelMismatch, AThrustEstimateBiasLeavesTheSteadyErrorOfThePapersResult) {
  // The estimate reads 3 % low: the loop holds F_hat on the limit, so the true thrust sits 1/0.97.
  const auto r = run("9.0", "450.0e3", "", 200, 0.0, "controller_model: {thrust_bias: 0.97}\n");
  EXPECT_NEAR(mean_thrust_over(r, 150.0) / (450e3 / 0.97), 1.0, 0.003);
}

TEST(ModelMismatch, TheMarginCoversTheBias) {
  const auto r = run("9.0", "450.0e3", "", 200, 0.03, "controller_model: {thrust_bias: 0.97}\n");
  EXPECT_LE(mean_thrust_over(r, 150.0), 1.003 * 450e3);
  EXPECT_GE(mean_thrust_over(r, 150.0), 0.99 * 450e3);
}

TEST(ModelMismatch, AWrongAirDensityMovesTheThrustByLessThanItself) {
  // The controller assumes 3 % less air than there is: the I&I estimate of the wind rises by
  // about a third of that, and F_hat ~ rho_c v_hat^2 reads about 1 % low.
  const auto r =
      run("9.0", "450.0e3", "", 200, 0.0, "controller_model: {air_density_kg_m3: 1.188}\n");
  const double ratio = mean_thrust_over(r, 150.0) / 450e3;
  EXPECT_GT(ratio, 1.0);
  EXPECT_LT(ratio, 1.02);
}
