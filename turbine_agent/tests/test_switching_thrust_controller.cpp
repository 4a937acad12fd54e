// SwitchingThrustController: the seed paper's integral switching law, its anti-windup and its
// activation from greedy operation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>

#include "turbine_agent/control/switching_thrust_controller.h"
#include "turbine_agent/control/thrust_loop_design.h"

using namespace farm;
using Mode = control::SwitchingThrustController::Mode;

namespace {
constexpr double kDt = 0.05;
constexpr double kLimit = 500.0e3;  // N
constexpr double kPref = 5.0e6;     // W
constexpr double kPmin = 1.0e6;     // W

double paper_ki() {
  return control::design_thrust_loop({0.067625, 0.625}, 0.7).ki_w_per_n_s;
}

control::SwitchingThrustController make(double kp = 0.0) {
  return control::SwitchingThrustController({kp, paper_ki(), kPmin, kDt});
}

// Uniform double in [0, 1) from the top 53 bits of one raw 64-bit draw (the standard
// distributions are implementation-defined; this is the same on every platform).
double unit(std::mt19937_64& g) {
  return static_cast<double>(g() >> 11) * 0x1.0p-53;
}

control::SwitchingThrustController::Inputs at(double thrust, double p_ref = kPref,
                                              double p_av = kPref) {
  return {p_ref, kLimit, thrust, p_av};
}
}  // namespace

TEST(SwitchingThrustController, RejectsBadParameters) {
  EXPECT_THROW(control::SwitchingThrustController({0, 0.0, kPmin, kDt}), std::invalid_argument);
  EXPECT_THROW(control::SwitchingThrustController({0, -1.0, kPmin, kDt}), std::invalid_argument);
  EXPECT_THROW(control::SwitchingThrustController({0, 2.9, kPmin, 0.0}), std::invalid_argument);
  EXPECT_THROW(control::SwitchingThrustController({0, 2.9, -1.0, kDt}), std::invalid_argument);
}

TEST(SwitchingThrustController, BelowTheLimitPassesThePowerReferenceBitForBit) {
  auto c = make();
  std::mt19937_64 g(20220608);
  for (int k = 0; k < 20000; ++k) {
    // Thrust anywhere in [0, limit) (e = 0 exactly is also open), any P_ref and P_av.
    const double thrust = kLimit * unit(g);
    const double p_ref = 1.0e7 * unit(g) + 1.0;
    const double p_av = 1.0e7 * unit(g);
    const auto out = c.step(at(thrust, p_ref, p_av));
    ASSERT_EQ(out.u_w, 0.0) << k;
    ASSERT_EQ(out.demanded_power_w, p_ref) << k;
    ASSERT_EQ(out.mode, Mode::kPowerTracking) << k;
  }
  const auto at_limit = c.step(at(kLimit));
  EXPECT_EQ(at_limit.demanded_power_w, kPref);
  EXPECT_EQ(c.state().integral_w, 0.0);
  EXPECT_EQ(c.state().mode_switches, 0);
}

TEST(SwitchingThrustController, ActivatesAsSoonAsTheThrustExceedsTheLimit) {
  auto c = make();
  c.step(at(0.9 * kLimit));
  const double excess = 10.0e3;
  const auto out = c.step(at(kLimit + excess));
  EXPECT_EQ(out.mode, Mode::kThrustTracking);
  EXPECT_GT(out.u_w, 0.0);
  EXPECT_LT(out.demanded_power_w, kPref);
  EXPECT_DOUBLE_EQ(out.error_n, -excess);
  // K_P = 0: the first step of u is K_I dt (F_hat - F_ref).
  EXPECT_NEAR(out.u_w, paper_ki() * kDt * excess, 1e-9 * out.u_w);
  // And it keeps growing while the thrust stays above.
  const auto next = c.step(at(kLimit + excess));
  EXPECT_NEAR(next.u_w, 2.0 * out.u_w, 1e-9 * out.u_w);
  EXPECT_EQ(c.state().mode_switches, 1);
}

class SwitchingRandom : public ::testing::TestWithParam<double> {};

TEST_P(SwitchingRandom, UIsNeverNegativeAndNeverAsksForMoreThanPref) {
  const double kp = GetParam();
  auto c = make(kp);
  std::mt19937_64 g(42);
  long steps_active = 0, observed_switches = 0;
  Mode last = Mode::kPowerTracking;
  for (int k = 0; k < 200000; ++k) {
    // Slowly wandering P_ref and a thrust that spends long stretches on either side of the limit.
    const double p_ref = 3.0e6 + 4.0e6 * unit(g);
    const bool above = (k / 500) % 2 == 0;
    const double thrust = kLimit * ((above ? 1.03 : 0.85) + 0.2 * (unit(g) - 0.5));
    const auto out = c.step(at(thrust, p_ref, 1.0e7 * unit(g)));
    ASSERT_GE(out.u_w, 0.0) << k;
    ASSERT_LE(out.demanded_power_w, p_ref) << k;
    ASSERT_EQ(out.demanded_power_w, p_ref - out.u_w) << k;
    ASSERT_GE(c.state().integral_w, 0.0) << k;  // u_I = -K_I e_I, e_I <= 0
    if (kp == 0.0) {
      ASSERT_GE(out.demanded_power_w, kPmin * (1 - 1e-12)) << k;
    }
    if (out.mode == Mode::kThrustTracking) ++steps_active;
    if (out.mode != last) ++observed_switches;
    last = out.mode;
  }
  // The sequence exercised both modes many times, and mode_switches counted every transition.
  EXPECT_GT(steps_active, 20000);
  EXPECT_LT(steps_active, 180000);
  EXPECT_GT(observed_switches, 10);
  EXPECT_EQ(c.state().mode_switches, observed_switches);
}

INSTANTIATE_TEST_SUITE_P(SwitchingKp, SwitchingRandom, ::testing::Values(0.0, 0.5));

TEST(SwitchingThrustController, ReturnsToExactlyZeroWithinTheIntegralsTime) {
  auto c = make();
  const double excess = 20.0e3, margin = 10.0e3;
  const int n_above = 400;  // 20 s above the limit
  for (int k = 0; k < n_above; ++k) c.step(at(kLimit + excess));
  const double e_i = -c.state().integral_w / paper_ki();
  EXPECT_NEAR(e_i, -n_above * kDt * excess, 1e-9 * n_above * kDt * excess);
  ASSERT_GT(c.step(at(kLimit - margin)).u_w, 0.0);  // still reducing just after the drop
  // The integral climbs back at dt * margin a step: it needs |e_I| / (dt margin) = 800 steps.
  const int needed = static_cast<int>(std::ceil(-e_i / (kDt * margin)));
  int zero_at = -1;
  double last_u = 1e300;
  for (int k = 1; k < 2 * needed; ++k) {
    const auto out = c.step(at(kLimit - margin));
    ASSERT_LE(out.u_w, last_u) << k;  // u decreases monotonically
    last_u = out.u_w;
    if (out.u_w == 0.0) {
      zero_at = k;
      break;
    }
  }
  ASSERT_GT(zero_at, 0) << "u never returned to 0";
  EXPECT_GE(zero_at, needed - 2);
  EXPECT_LE(zero_at, needed + 1);
  EXPECT_EQ(c.state().integral_w, 0.0);
  // From the next step on: open loop, power tracking, P_dem == P_ref bit for bit.
  for (int k = 0; k < 100; ++k) {
    const auto out = c.step(at(kLimit - margin));
    ASSERT_EQ(out.mode, Mode::kPowerTracking);
    ASSERT_EQ(out.u_w, 0.0);
    ASSERT_EQ(out.demanded_power_w, kPref);
  }
  EXPECT_EQ(c.state().mode_switches, 2);
}

TEST(SwitchingThrustController, AntiWindupSaturatesAtPrefMinusMinimumAndRecoversPromptly) {
  auto c = make();
  const double ki = paper_ki();
  control::SwitchingThrustController::Outputs out;
  // 2000 s far above the limit: an unclamped integral would reach -2000 * 300e3 N s.
  for (int k = 0; k < 40000; ++k) out = c.step(at(kLimit + 300.0e3));
  EXPECT_NEAR(out.u_w, kPref - kPmin, 1e-6);
  EXPECT_NEAR(out.demanded_power_w, kPmin, 1e-6);
  EXPECT_NEAR(c.state().integral_w, kPref - kPmin, 1e-6);
  // A lower P_ref moves the bound with it at once.
  out = c.step(at(kLimit + 300.0e3, 3.0e6));
  EXPECT_NEAR(out.u_w, 3.0e6 - kPmin, 1e-6);
  for (int k = 0; k < 1000; ++k) out = c.step(at(kLimit + 300.0e3));
  EXPECT_NEAR(out.u_w, kPref - kPmin, 1e-6);
  // The thrust drops 50 kN below the limit: u starts falling at the next step and is back at 0
  // within (P_ref - P_min) / (K_I margin) (27 s), not the ~12000 s a wound-up integral needs.
  const double margin = 50.0e3;
  const double bound_s = (kPref - kPmin) / (ki * margin);
  out = c.step(at(kLimit - margin));
  EXPECT_LT(out.u_w, kPref - kPmin - 0.5 * ki * kDt * margin);
  int k = 1;
  while (out.u_w > 0.0 && k < 100000) {
    out = c.step(at(kLimit - margin));
    ++k;
  }
  EXPECT_EQ(out.u_w, 0.0);
  EXPECT_LE(k * kDt, bound_s + 2 * kDt);
  EXPECT_GE(k * kDt, bound_s - 2 * kDt);
}

TEST(SwitchingThrustController, PrefBelowTheMinimumLeavesNothingToTakeOff) {
  auto c = make();
  for (int k = 0; k < 100; ++k) {
    const auto out = c.step(at(kLimit + 100.0e3, 0.5 * kPmin));
    ASSERT_EQ(out.u_w, 0.0);
    ASSERT_EQ(out.demanded_power_w, 0.5 * kPmin);
  }
}

TEST(SwitchingThrustController, ModeSwitchesCountsTransitions) {
  auto c = make();
  auto hold_above = [&](int n) {
    for (int k = 0; k < n; ++k) c.step(at(kLimit + 10.0e3));
  };
  // Below until the integral is back at 0 and the mode is power tracking again.
  auto release = [&] {
    for (int k = 0; k < 100000 && c.step(at(kLimit - 50.0e3)).mode != Mode::kPowerTracking; ++k) {
    }
  };
  EXPECT_EQ(c.state().mode_switches, 0);
  c.step(at(kLimit - 1.0));
  EXPECT_EQ(c.state().mode_switches, 0);
  hold_above(10);
  EXPECT_EQ(c.state().mode, Mode::kThrustTracking);
  EXPECT_EQ(c.state().mode_switches, 1);
  // A short dip below the limit with e_I < 0 keeps the loop closed: no switch.
  c.step(at(kLimit - 1.0));
  EXPECT_EQ(c.state().mode_switches, 1);
  release();
  EXPECT_EQ(c.state().mode, Mode::kPowerTracking);
  EXPECT_EQ(c.state().mode_switches, 2);
  for (int cycle = 0; cycle < 5; ++cycle) {
    hold_above(20);
    release();
  }
  EXPECT_EQ(c.state().mode_switches, 12);
  c.reset();
  EXPECT_EQ(c.state().mode_switches, 0);
  EXPECT_EQ(c.state().integral_w, 0.0);
}

TEST(SwitchingThrustController, ActivationFromGreedyStartsAtTheAvailablePower) {
  const double ki = paper_ki();
  const double p_ref = 8.0e6, p_av = 5.4e6, excess = 10.0e3;
  auto c = make();
  c.step(at(0.8 * kLimit, p_ref, p_av));  // greedy, below the limit: untouched
  const auto first = c.step(at(kLimit + excess, p_ref, p_av));
  EXPECT_EQ(first.mode, Mode::kThrustTracking);
  // P_dem starts at P_av and goes down from there by the first integral step only.
  EXPECT_NEAR(first.demanded_power_w, p_av - ki * kDt * excess, 1e-6);
  EXPECT_NEAR(first.u_w, (p_ref - p_av) + ki * kDt * excess, 1e-6);
  // Once closed, a change of P_av does not re-seed the integral.
  const auto second = c.step(at(kLimit + excess, p_ref, 4.0e6));
  EXPECT_NEAR(second.demanded_power_w, p_av - 2 * ki * kDt * excess, 1e-6);

  // Without the seeding case (P_ref within what the wind gives, or P_av unknown = 0) u starts
  // from 0.
  for (double av : {p_ref, 9.0e6, 0.0}) {
    auto d = make();
    const auto o = d.step(at(kLimit + excess, p_ref, av));
    EXPECT_NEAR(o.u_w, ki * kDt * excess, 1e-6) << av;
  }
}

TEST(SwitchingThrustController, InitialiseHoldingHoldsU) {
  auto c = make();
  c.initialise_holding(1.2e6);
  EXPECT_EQ(c.state().mode, Mode::kThrustTracking);
  const auto out = c.step(at(kLimit));  // on the limit: e = 0, u held
  EXPECT_NEAR(out.u_w, 1.2e6, 1e-6);
  EXPECT_EQ(out.mode, Mode::kThrustTracking);
  EXPECT_EQ(c.state().mode_switches, 0);
  c.initialise_holding(0.0);
  EXPECT_EQ(c.step(at(kLimit)).u_w, 0.0);
  EXPECT_EQ(c.state().mode, Mode::kPowerTracking);
}

// The feed-forward: P_dem goes to P_ff through the first-order filter, from what the turbine makes.
namespace {
control::SwitchingThrustController make_ff(double corner_rad_s = 0.2) {
  return control::SwitchingThrustController({2.0, 0.3, kPmin, kDt, 0.0, corner_rad_s});
}
control::SwitchingThrustController::Inputs ff_at(double thrust, double p_ff, double p_ref = kPref,
                                                 double p_av = kPref, double kp = -1,
                                                 double ki = -1) {
  return {p_ref, kLimit, thrust, p_av, p_ff, kp, ki};
}
}  // namespace

TEST(SwitchingFeedforward, DemandGoesToTheFeedforwardThroughItsFilterFromTheAvailablePower) {
  auto c = make_ff(0.2);
  const double p_av = 4.0e6, p_ff = 3.0e6;
  // At the target (e = 0) only the feed-forward moves u.
  auto out = c.step(ff_at(kLimit, p_ff, 8.0e6, p_av));
  const double alpha = 1.0 - std::exp(-0.2 * kDt);
  EXPECT_NEAR(out.demanded_power_w, p_av + alpha * (p_ff - p_av), 1e-6);
  EXPECT_EQ(out.mode, Mode::kThrustTracking);
  for (int k = 0; k < 2000; ++k) out = c.step(ff_at(kLimit, p_ff, 8.0e6, p_av));
  EXPECT_NEAR(out.demanded_power_w, p_ff, 1.0);
  // A P_ref step while limited leaves P_dem where the limit holds.
  out = c.step(ff_at(kLimit, p_ff, 9.0e6, p_av));
  EXPECT_NEAR(out.demanded_power_w, p_ff, 1.0);
}

TEST(SwitchingFeedforward, ReleasesToExactlyPrefOnceTheLimitCannotBind) {
  auto c = make_ff(0.2);
  for (int k = 0; k < 400; ++k) c.step(ff_at(kLimit, 3.0e6));
  // The wind falls: no feed-forward, thrust below the target; the filter climbs back to P_c,
  // the integral unwinds, and from then on P_dem == P_ref bit for bit.
  control::SwitchingThrustController::Outputs out;
  int open_at = -1;
  for (int k = 0; k < 20000; ++k) {
    out = c.step(ff_at(kLimit - 50.0e3, control::SwitchingThrustController::kNoFeedforward));
    if (out.mode == Mode::kPowerTracking && open_at < 0) open_at = k;
  }
  ASSERT_GT(open_at, 0);
  EXPECT_EQ(out.u_w, 0.0);
  EXPECT_EQ(out.demanded_power_w, kPref);
  EXPECT_FALSE(c.state().feedforward_active);
  EXPECT_EQ(c.state().integral_w, 0.0);
}

TEST(SwitchingFeedforward, ScheduledGainsChangeTheIncrementsNotTheStoredIntegral) {
  auto c = make_ff(0.0);
  for (int k = 0; k < 100; ++k) c.step(ff_at(kLimit + 10.0e3, 3.0e6, kPref, kPref, 2.0, 0.3));
  // At e = 0 a tenfold gain change leaves u where it was: no bump.
  const double u0 = c.step(ff_at(kLimit, 3.0e6, kPref, kPref, 2.0, 0.3)).u_w;
  const double u1 = c.step(ff_at(kLimit, 3.0e6, kPref, kPref, 20.0, 3.0)).u_w;
  EXPECT_EQ(u0, u1);
}

TEST(SwitchingFeedforward, NeverNegativeNeverAbovePrefWithGainsAndFeedforwardMoving) {
  auto c = make_ff(0.2);
  std::mt19937_64 g(7);
  for (int k = 0; k < 50000; ++k) {
    const double p_ref = 1.0e7 * unit(g) + 1.0;
    const double p_ff =
        unit(g) < 0.2 ? control::SwitchingThrustController::kNoFeedforward : 1.0e7 * unit(g);
    const auto out = c.step(ff_at(kLimit * (0.5 + unit(g)), p_ff, p_ref, 1.0e7 * unit(g),
                                  5.0 * unit(g), 1.0 * unit(g)));
    ASSERT_GE(out.u_w, 0.0) << k;
    ASSERT_LE(out.demanded_power_w, p_ref) << k;
    ASSERT_GE(out.demanded_power_w, std::min(p_ref, kPmin) * (1 - 1e-12)) << k;
  }
}

TEST(SwitchingFeedforward, TrimmedStartHoldsTheTrimmedDemandAtTheFirstStep) {
  auto c = make_ff(0.2);
  const double p_ref = 8.0e6, p_ff = 3.1e6, p_trim = 3.0e6;  // the trim differs from the map
  c.initialise_holding(p_ref - p_trim, p_ref, p_ff);
  const auto out = c.step(ff_at(kLimit, p_ff, p_ref, 5.0e6));
  EXPECT_NEAR(out.demanded_power_w, p_trim, 1e-6);
  EXPECT_EQ(out.mode, Mode::kThrustTracking);
}

TEST(SwitchingFeedforward, ThrustMarginTracksBelowTheLimit) {
  control::SwitchingThrustController c({2.0, 0.3, kPmin, kDt, 0.05, 0.2});
  const auto out = c.step(ff_at(kLimit, control::SwitchingThrustController::kNoFeedforward));
  EXPECT_DOUBLE_EQ(out.thrust_target_n, 0.95 * kLimit);
  EXPECT_LT(out.error_n, 0.0);  // at the limit is above the target: the loop closes
  EXPECT_EQ(out.mode, Mode::kThrustTracking);
  EXPECT_THROW(control::SwitchingThrustController({2.0, 0.3, kPmin, kDt, 0.5, 0.2}),
               std::invalid_argument);
}

// The correction u never goes negative: with the loop closed (u_I > 0) a thrust well below the
// target makes the P term -K_P e outweigh the integral, u_I - K_P e < 0; u is then 0, not the
// negative correction that would ask for more than P_ref, and the integral keeps its value
// (u_I - K_I dt e, still > 0: the loop stays closed). K_P = 0.5 W/N > K_I dt, so an error e
// with K_I dt e < u_I < K_P e exists; the geometric mean of u_I / K_P and u_I / (K_I dt) is one.
TEST(SwitchingThrustController, NegativeCorrectionIsRejected) {
  const double kp = 0.5, ki = paper_ki();
  ASSERT_GT(kp, ki * kDt);
  auto c = make(kp);
  const double excess = 20.0e3;
  for (int k = 0; k < 200; ++k) c.step(at(kLimit + excess));
  const double u_i = c.state().integral_w;
  EXPECT_NEAR(u_i, 200 * ki * kDt * excess, 1e-9 * u_i);
  const double e = u_i / std::sqrt(kp * ki * kDt);
  ASSERT_GT(kp * e, u_i);
  ASSERT_LT(ki * kDt * e, u_i);
  const auto out = c.step(at(kLimit - e));
  EXPECT_EQ(out.mode, Mode::kThrustTracking);
  EXPECT_DOUBLE_EQ(out.error_n, e);
  EXPECT_EQ(out.u_w, 0.0) << "u_I + K_P e_tilde = " << u_i - ki * kDt * e - kp * e;
  EXPECT_EQ(out.demanded_power_w, kPref);
  EXPECT_NEAR(c.state().integral_w, u_i - ki * kDt * e, 1e-9 * u_i);
  // A larger error takes the integral to its floor, 0, and never below; the loop opens.
  const auto next = c.step(at(kLimit - 100 * e));
  EXPECT_EQ(next.u_w, 0.0);
  EXPECT_EQ(next.demanded_power_w, kPref);
  EXPECT_EQ(c.state().integral_w, 0.0);
  EXPECT_EQ(c.step(at(kLimit - e)).mode, Mode::kPowerTracking);
}
