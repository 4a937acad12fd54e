// Acceptance of the thrust loop on the real plant (one turbine, its trimmed start, the controller
// as shipped), for each shipped turbine (DTU 10 MW, NREL 5 MW, IEA 15 MW): the transients a user
// meets. The cases were written for the DTU 10 MW (450 kN limit, 47 % of its greedy thrust at
// 9 m/s); on the others every thrust limit is scaled by the ratio of the turbine's greedy thrust
// at 9 m/s to the DTU's, and every power reference by the ratio of its greedy power at the case's
// wind to the DTU's (greedy figures in kShipped, from the plant at steady state).
//  * A limit switched on (from greedy and from derated operation), a limit lowered in steps, a
//    power-reference step while limited, in uniform wind: once the thrust is within 2 % of the
//    limit it stays at or below 1.02 F_ref (at most 2 s above in all), and the tower-base moment
//    does not ring (its swing from 30 s after that is within what +/- 2 % of the limit gives,
//    0.04 F_ref h_hub). These run with no margin (the loop tracks the limit itself), the
//    strictest case.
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
#include <ostream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "farmsim/lib/simulation.h"
#include "paths.h"
#include "scratch_dir.h"

using namespace farm;

namespace {

// A shipped turbine and its greedy steady state in uniform wind (farmsim run, no limit, 60 s).
struct Shipped {
  const char* name;
  double greedy_thrust_n[3];  // at 7, 9, 11 m/s
  double greedy_power_w[3];
};
constexpr Shipped kDtu{"dtu10mw", {583.33e3, 964.29e3, 1440.48e3}, {2.4703e6, 5.2503e6, 9.5859e6}};
constexpr Shipped kShipped[] = {
    kDtu,
    {"nrel5mw", {302.33e3, 481.40e3, 693.62e3}, {1.1502e6, 2.4485e6, 4.4475e6}},
    {"iea15mw", {1113.52e3, 1840.72e3, 2029.74e3}, {4.3271e6, 9.1967e6, 15.0e6}},
};
std::ostream& operator<<(std::ostream& o, const Shipped& t) {
  return o << t.name;
}

int wind_index(double v) {
  return v < 8 ? 0 : (v < 10 ? 1 : 2);
}
// The DTU case's thrust limit on this turbine: by the greedy thrust at 9 m/s.
double limit_n(const Shipped& t, double dtu_limit_n) {
  return dtu_limit_n * t.greedy_thrust_n[1] / kDtu.greedy_thrust_n[1];
}
// The DTU case's power reference at a wind on this turbine: by the greedy power there.
double power_w(const Shipped& t, double dtu_power_w, double wind_m_s) {
  const int i = wind_index(wind_m_s);
  return dtu_power_w * t.greedy_power_w[i] / kDtu.greedy_power_w[i];
}
std::string num(double x) {
  std::ostringstream o;
  o.precision(10);
  o << x;
  return o.str();
}
std::string limit_step(double limit) {
  return "{type: steps, initial: 1.0e12, times_s: [100], values: [" + num(limit) + "]}";
}

// One turbine under its shipped controller; the arguments are the scenario's YAML values.
sim::RunResult run(const Shipped& t, const std::string& wind, const std::string& limit,
                   const std::string& power = "", double duration_s = 300,
                   double margin = 0.0,  // negative: the controller's
                   const std::string& extra = "") {
  test::ScratchDir dir("thrust_acceptance");
  std::ostringstream y;
  y << "name: thrust_acceptance\n"
    << "turbine: " << test::config(std::string("turbines/") + t.name + ".yaml").string() << "\n"
    << "controller: " << test::config(std::string("controllers/") + t.name + ".yaml").string()
    << "\n"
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
double allowed_moment_swing_n_m(const Shipped& t, double limit_n) {
  const double hub_height_m =
      core::load_turbine_config(test::config(std::string("turbines/") + t.name + ".yaml"))
          .rotor.hub_height_m;
  return 0.04 * limit_n * hub_height_m;
}

void expect_held(const Shipped& t, const sim::RunResult& r, double from_s, double to_s,
                 double limit_n) {
  const Window w = window(r, from_s, to_s);
  ASSERT_GE(w.band_s, 0.0) << "the thrust never came within 2 % of the limit";
  EXPECT_LE(w.above_s, 2.0) << "peak " << w.peak_ratio << " F_ref";
  if (to_s - w.band_s > 60.0) {
    EXPECT_LE(w.moment_swing_n_m, allowed_moment_swing_n_m(t, limit_n));
  }
}

std::string turbine_name(const ::testing::TestParamInfo<Shipped>& info) {
  return info.param.name;
}
std::string turbine_wind_name(const ::testing::TestParamInfo<std::tuple<Shipped, double>>& info) {
  return std::string(std::get<0>(info.param).name) + "_" +
         std::to_string(static_cast<int>(std::get<1>(info.param))) + "ms";
}

}  // namespace

class LimitSwitchedOn : public ::testing::TestWithParam<std::tuple<Shipped, double>> {};

TEST_P(LimitSwitchedOn, FromGreedyItHoldsWithoutRinging) {
  const auto& [t, v] = GetParam();
  const double limit = limit_n(t, 450e3);
  const auto r = run(t, num(v), limit_step(limit));
  expect_held(t, r, 100.0, 300.0, limit);
}

TEST_P(LimitSwitchedOn, FromDeratedOperationItHoldsWithoutRinging) {
  const auto& [t, v] = GetParam();
  // Derated to about 85 % of what the wind gives; the limit is well below that point's thrust.
  const double p_ref = power_w(t, v < 8 ? 2.1e6 : (v < 10 ? 4.5e6 : 8.0e6), v);
  const double limit = limit_n(t, v < 8 ? 380e3 : 450e3);
  const auto r = run(t, num(v), limit_step(limit), num(p_ref));
  expect_held(t, r, 100.0, 300.0, limit);
}

INSTANTIATE_TEST_SUITE_P(Winds, LimitSwitchedOn,
                         ::testing::Combine(::testing::ValuesIn(kShipped),
                                            ::testing::Values(7.0, 9.0, 11.0)),
                         turbine_wind_name);

class LimitLowered : public ::testing::TestWithParam<std::tuple<Shipped, double>> {};

TEST_P(LimitLowered, InStepsEachNewLimitHolds) {
  const auto& [t, v] = GetParam();
  const double l0 = limit_n(t, 500e3), l1 = limit_n(t, 450e3), l2 = limit_n(t, 400e3);
  const auto r = run(t, num(v),
                     "{type: steps, initial: " + num(l0) + ", times_s: [100, 200], values: [" +
                         num(l1) + ", " + num(l2) + "]}",
                     "", 300);
  expect_held(t, r, 0.0, 100.0, l0);
  expect_held(t, r, 100.0, 200.0, l1);
  expect_held(t, r, 200.0, 300.0, l2);
}

INSTANTIATE_TEST_SUITE_P(Winds, LimitLowered,
                         ::testing::Combine(::testing::ValuesIn(kShipped),
                                            ::testing::Values(9.0, 11.0)),
                         turbine_wind_name);

class ShippedTurbine : public ::testing::TestWithParam<Shipped> {};

TEST_P(ShippedTurbine, PowerReferenceStepDownAndUpWhileLimitedTheLimitHolds) {
  const Shipped& t = GetParam();
  const double limit = limit_n(t, 450e3);
  const auto r = run(t, "11.0", num(limit),
                     "{type: steps, initial: " + num(power_w(t, 9.0e6, 11)) +
                         ", times_s: [100, 200], values: [" + num(power_w(t, 6.0e6, 11)) + ", " +
                         num(power_w(t, 9.0e6, 11)) + "]}",
                     300);
  expect_held(t, r, 0.0, 300.0, limit);
  // The limit binds at both references: P_dem never goes back to P_ref.
  const auto& mode = r.series.column("Mode");
  EXPECT_EQ(*std::min_element(mode.begin(), mode.end()), 1.0);
}

TEST_P(ShippedTurbine, WindGustsRisingSevenToThirteenUnderALimitPeakAtMostFivePercent) {
  const Shipped& t = GetParam();
  // 1 m/s in 10 s every 60 s, from 7 to 13 m/s.
  const auto r = run(t,
                     "{type: ramps, times_s: [0, 50, 60, 110, 120, 170, 180, 230, 240, 290, "
                     "300, 350, 360], values: [7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13]}",
                     num(limit_n(t, 450e3)), "", 420, -1.0);
  for (int k = 1; k < 7; ++k) {
    const Window w = window(r, 60.0 * k - 10.0, 60.0 * k + 50.0);
    ASSERT_GE(w.band_s, 0.0) << k;
    EXPECT_LE(w.peak_ratio, 1.05) << "gust " << k;
    EXPECT_LE(w.above_s, 5.0) << "gust " << k;
  }
}

TEST_P(ShippedTurbine, WindStepsSevenToThirteenUnderALimitTheJumpIsAllThereIs) {
  const Shipped& tb = GetParam();
  const double limit_kn = limit_n(tb, 450e3) / 1e3;
  // A true step of 1 m/s every 60 s, held, from 7 to 13 m/s. The rotor's thrust follows the wind
  // within the step (quasi-steady aerodynamics, F ~ v^2: 1.18 to 1.22 F_ref from 0.97 F_ref here)
  // before the estimator or the loop can see it, so no causal controller keeps that sample below
  // 1.05 F_ref. What the loop owes: nothing above the jump itself, back within 2 % in at most
  // 5 s, and at most 1.05 F_ref from 5 s after the step on.
  const auto r = run(
      tb,
      "{type: steps, initial: 7, times_s: [60, 120, 180, 240, 300, 360], values: [8, 9, 10, 11, "
      "12, 13]}",
      num(limit_kn * 1e3), "", 420, -1.0);
  const auto& t = r.series.column("Time_s");
  const auto& f = r.series.column("RotThrust_kN");
  for (int k = 1; k < 7; ++k) {
    const double step_s = 60.0 * k;
    const Window w = window(r, step_s - 10.0, step_s + 50.0);
    ASSERT_GE(w.band_s, 0.0) << k;
    EXPECT_LE(w.above_s, 5.0) << "step " << k;
    double jump = 0, later = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] >= step_s && jump == 0) jump = f[i] / limit_kn;
      if (t[i] >= step_s + 5.0 && t[i] < step_s + 50.0) later = std::max(later, f[i] / limit_kn);
    }
    EXPECT_GT(jump, 1.1) << "step " << k << ": the wind step itself";
    EXPECT_LE(w.peak_ratio, jump + 1e-9) << "step " << k << ": overshoot beyond the jump";
    EXPECT_LE(later, 1.05) << "step " << k;
  }
}

class Turbulence : public ::testing::TestWithParam<std::tuple<Shipped, double>> {};

TEST_P(Turbulence, TenPercentWithTheShippedMargin) {
  const auto& [tb, v] = GetParam();
  const double limit_kn = limit_n(tb, 450e3) / 1e3;
  const auto r = run(tb, "{type: turbulent, mean_m_s: " + num(v) + ", turbulence_intensity: 0.10}",
                     num(limit_kn * 1e3), "", 600, -1.0);
  const auto& t = r.series.column("Time_s");
  const auto& f = r.series.column("RotThrust_kN");
  double peak = 0;
  long above = 0, n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < 30.0) continue;
    peak = std::max(peak, f[i] / limit_kn);
    above += f[i] > 1.02 * limit_kn;
    ++n;
  }
  EXPECT_LE(peak, 1.10);
  EXPECT_LE(static_cast<double>(above) / static_cast<double>(n), 0.05);
}

INSTANTIATE_TEST_SUITE_P(MeanWinds, Turbulence,
                         ::testing::Combine(::testing::ValuesIn(kShipped),
                                            ::testing::Values(9.0, 11.0, 12.0, 13.0)),
                         turbine_wind_name);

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

class ModelMismatch : public ::testing::TestWithParam<Shipped> {};

TEST_P(ModelMismatch, AThrustEstimateBiasLeavesTheSteadyErrorOfThePapersResult) {
  // The estimate reads 3 % low: the loop holds F_hat on the limit, so the true thrust sits 1/0.97.
  const double limit = limit_n(GetParam(), 450e3);
  const auto r =
      run(GetParam(), "9.0", num(limit), "", 200, 0.0, "controller_model: {thrust_bias: 0.97}\n");
  EXPECT_NEAR(mean_thrust_over(r, 150.0) / (limit / 0.97), 1.0, 0.003);
}

TEST_P(ModelMismatch, TheMarginCoversTheBias) {
  const double limit = limit_n(GetParam(), 450e3);
  const auto r =
      run(GetParam(), "9.0", num(limit), "", 200, 0.03, "controller_model: {thrust_bias: 0.97}\n");
  EXPECT_LE(mean_thrust_over(r, 150.0), 1.003 * limit);
  EXPECT_GE(mean_thrust_over(r, 150.0), 0.99 * limit);
}

TEST_P(ModelMismatch, AWrongAirDensityMovesTheThrustByLessThanItself) {
  // The controller assumes 3 % less air than there is: the I&I estimate of the wind rises by
  // about a third of that, and F_hat ~ rho_c v_hat^2 reads about 1 % low.
  const double limit = limit_n(GetParam(), 450e3);
  const auto r = run(GetParam(), "9.0", num(limit), "", 200, 0.0,
                     "controller_model: {air_density_kg_m3: 1.188}\n");
  const double ratio = mean_thrust_over(r, 150.0) / limit;
  EXPECT_GT(ratio, 1.0);
  EXPECT_LT(ratio, 1.02);
}

INSTANTIATE_TEST_SUITE_P(Turbines, ShippedTurbine, ::testing::ValuesIn(kShipped), turbine_name);
INSTANTIATE_TEST_SUITE_P(Turbines, ModelMismatch, ::testing::ValuesIn(kShipped), turbine_name);
