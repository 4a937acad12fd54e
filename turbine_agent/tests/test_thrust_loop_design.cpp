// Design of the thrust-tracking PI on the seed paper's identified model G(s) = A/(s + B), and the
// closed loop of the real switching controller around an exact discretisation of G.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "paths.h"
#include "turbine_agent/control/controller_config.h"
#include "turbine_agent/control/switching_thrust_controller.h"
#include "turbine_agent/control/thrust_loop_design.h"

using namespace farm;

namespace {
// The seed paper's G(s) (Bode caption of its Fig. 3): A in N/(W s), B in 1/s.
constexpr control::FirstOrderModel kPaper{0.067625, 0.625};
constexpr double kZeta = 0.7;

// L(j w) = K(j w) G(j w) with K(s) = K_P + K_I / s, computed directly in complex arithmetic
// (independent of the closed-form expressions of loop_margins).
std::complex<double> loop_gain(const control::FirstOrderModel& g,
                               const control::ThrustLoopDesign& k, double w) {
  const std::complex<double> s(0.0, w);
  return (k.kp_w_per_n + k.ki_w_per_n_s / s) * g.a_n_per_w_s / (s + g.b_per_s);
}

struct StepResponse {
  double overshoot = 0;         // (F_ref - min F) / (F_0 - F_ref)
  double final_error_n = 0;     // |F - F_ref| at the end
  double final_u_w = 0;         // u at the end
  double settle_time_s = 0;     // last time |F - F_ref| > 2 % of the step
  bool always_tracking = true;  // the loop stayed closed throughout
};

// Closed loop: SwitchingThrustController -> y[k+1] = a y[k] + (A/B)(1 - a) P_dem[k],
// a = exp(-B dt) (G discretised exactly under a zero-order hold). Starts at the steady thrust of
// P_ref, above the limit, so the loop activates at k = 0 and steps the thrust down to the limit.
StepResponse thrust_step(double dt, double p_ref_w, double limit_n, double duration_s) {
  const auto design = control::design_thrust_loop(kPaper, kZeta);
  control::SwitchingThrustController c({design.kp_w_per_n, design.ki_w_per_n_s, 0.0, dt});
  const double a = std::exp(-kPaper.b_per_s * dt);
  const double gain = kPaper.a_n_per_w_s / kPaper.b_per_s;
  double y = gain * p_ref_w;
  const double y0 = y;
  StepResponse r;
  double y_min = y;
  const long steps = std::lround(duration_s / dt);
  for (long k = 0; k <= steps; ++k) {
    const auto out = c.step({p_ref_w, limit_n, y, p_ref_w});
    if (out.mode != control::SwitchingThrustController::Mode::kThrustTracking) {
      r.always_tracking = false;
    }
    if (std::abs(y - limit_n) > 0.02 * (y0 - limit_n)) r.settle_time_s = k * dt;
    y_min = std::min(y_min, y);
    r.final_u_w = out.u_w;
    r.final_error_n = std::abs(y - limit_n);
    y = a * y + gain * (1.0 - a) * out.demanded_power_w;
  }
  r.overshoot = (limit_n - y_min) / (y0 - limit_n);
  return r;
}
}  // namespace

TEST(ThrustLoopDesign, PaperGainsFromPaperModel) {
  const auto d = control::design_thrust_loop(kPaper, kZeta);
  EXPECT_NEAR(d.ki_w_per_n_s, 2.947, 1e-3);
  EXPECT_NEAR(d.natural_frequency_rad_s, 0.4464, 5e-4);
  EXPECT_EQ(d.kp_w_per_n, 0.0);  // the paper's choice K_P = 0
  EXPECT_EQ(d.damping_ratio, kZeta);
  // The characteristic polynomial s^2 + B s + K_I A has the designed zeta and w_n.
  EXPECT_NEAR(kPaper.b_per_s, 2.0 * kZeta * d.natural_frequency_rad_s, 1e-12);
  EXPECT_NEAR(d.ki_w_per_n_s * kPaper.a_n_per_w_s,
              d.natural_frequency_rad_s * d.natural_frequency_rad_s, 1e-12);
}

TEST(ThrustLoopDesign, PaperPhaseMarginAndCrossover) {
  const auto d = control::design_thrust_loop(kPaper, kZeta);
  const auto m = control::loop_margins(kPaper, d);
  EXPECT_NEAR(m.phase_margin_deg, 65.2, 0.3);
  EXPECT_NEAR(m.crossover_rad_s, 0.2894, 1e-3);
  // Cross-check against L(j w) itself: unit gain at the crossover and the margin from its phase.
  const auto l = loop_gain(kPaper, d, m.crossover_rad_s);
  EXPECT_NEAR(std::abs(l), 1.0, 1e-9);
  EXPECT_NEAR(180.0 + std::arg(l) * 180.0 / std::numbers::pi, m.phase_margin_deg, 1e-9);
  // |L| falls through 1 there: above at half, below at double the crossover.
  EXPECT_GT(std::abs(loop_gain(kPaper, d, 0.5 * m.crossover_rad_s)), 1.0);
  EXPECT_LT(std::abs(loop_gain(kPaper, d, 2.0 * m.crossover_rad_s)), 1.0);
}

TEST(ThrustLoopDesign, MarginsWithProportionalGainMatchLoopGain) {
  // loop_margins handles K_P != 0 too (it is general in K): check it against L(j w).
  const control::ThrustLoopDesign k{1.5, 2.947, 0, 0};
  const auto m = control::loop_margins(kPaper, k);
  const auto l = loop_gain(kPaper, k, m.crossover_rad_s);
  EXPECT_NEAR(std::abs(l), 1.0, 1e-9);
  EXPECT_NEAR(180.0 + std::arg(l) * 180.0 / std::numbers::pi, m.phase_margin_deg, 1e-9);
}

TEST(ThrustLoopDesign, ConfiguredPaperModelIsThePapers) {
  const auto turbine = core::load_turbine_config(test::config("turbines/dtu10mw.yaml"));
  const auto cfg =
      control::load_controller_config(test::config("controllers/dtu10mw.yaml"), turbine);
  EXPECT_DOUBLE_EQ(cfg.thrust.paper.a_n_per_w_s, kPaper.a_n_per_w_s);
  EXPECT_DOUBLE_EQ(cfg.thrust.paper.b_per_s, kPaper.b_per_s);
  EXPECT_DOUBLE_EQ(cfg.thrust.damping_ratio, kZeta);
  EXPECT_NEAR(control::design_thrust_loop(cfg.thrust.paper, cfg.thrust.damping_ratio).ki_w_per_n_s,
              2.947, 1e-3);
}

TEST(ThrustLoopDesign, RejectsNonPositiveModelOrDamping) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double a : {0.0, -0.067625, nan}) {
    EXPECT_THROW(control::design_thrust_loop({a, 0.625}, kZeta), std::invalid_argument) << a;
  }
  for (double b : {0.0, -0.625, nan}) {
    EXPECT_THROW(control::design_thrust_loop({0.067625, b}, kZeta), std::invalid_argument) << b;
  }
  for (double z : {0.0, -0.7, nan}) {
    EXPECT_THROW(control::design_thrust_loop(kPaper, z), std::invalid_argument) << z;
  }
  EXPECT_NO_THROW(control::design_thrust_loop(kPaper, 1e-3));
}

class ThrustLoopStep : public ::testing::TestWithParam<double> {};

TEST_P(ThrustLoopStep, OvershootIsThatOfZeta07AndSettlesOnTheLimit) {
  const double dt = GetParam();
  const double p_ref = 5.0e6;    // steady thrust (A/B) P_ref = 541 kN
  const double limit = 450.0e3;  // a 91 kN step down
  const auto r = thrust_step(dt, p_ref, limit, 120.0);
  const double expected = std::exp(-std::numbers::pi * kZeta / std::sqrt(1 - kZeta * kZeta));
  EXPECT_NEAR(expected, 0.046, 1e-3);
  EXPECT_NEAR(r.overshoot, 0.046, 0.005) << "dt = " << dt;
  // Integral action: no steady error, and u is what holds G at the limit.
  EXPECT_LT(r.final_error_n, 1e-6 * limit);
  EXPECT_NEAR(r.final_u_w, p_ref - limit * kPaper.b_per_s / kPaper.a_n_per_w_s, 1.0);
  // 2 % settling of the continuous loop: 4 / (zeta w_n) = 12.8 s.
  EXPECT_GT(r.settle_time_s, 8.0);
  EXPECT_LT(r.settle_time_s, 16.0);
  // While the loop holds a reduction (e_I < 0) it stays in thrust tracking, undershoot included.
  EXPECT_TRUE(r.always_tracking);
}

INSTANTIATE_TEST_SUITE_P(ThrustLoopDt, ThrustLoopStep, ::testing::Values(0.05, 0.01));
