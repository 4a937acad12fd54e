// The low-pass filters of turbine_agent/control/low_pass_filter.h against the continuous step
// responses they discretise (bilinear rule: the error is O((w dt)^2)), their difference
// equations, rest at reset and the parameter checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "turbine_agent/control/low_pass_filter.h"

namespace {

using farm::control::FirstOrderLowPass;
using farm::control::SecondOrderLowPass;

// Unit-step response of w^2 / (s^2 + 2 zeta w s + w^2), underdamped (0 < zeta < 1).
double second_order_step(double w, double zeta, double t) {
  const double wd = w * std::sqrt(1.0 - zeta * zeta);
  const double phi = std::acos(zeta);
  return 1.0 - std::exp(-zeta * w * t) / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * t + phi);
}

TEST(SecondOrderLowPass, StepResponseFollowsTheContinuousFilter) {
  const double w = 2.0, zeta = 0.7, dt = 1e-3;
  SecondOrderLowPass f({w, zeta, dt});
  f.reset(0.0);
  double worst = 0;
  for (int k = 1; k <= 10000; ++k) {
    const double y = f.step(1.0);
    // The bilinear rule's input is the trapezoid over [t_k-1, t_k]: half a step of delay.
    worst = std::max(worst, std::abs(y - second_order_step(w, zeta, (k - 0.5) * dt)));
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(SecondOrderLowPass, OvershootsAsTheDampingRatioSays) {
  const double w = 5.0, zeta = 0.5, dt = 1e-3;
  SecondOrderLowPass f({w, zeta, dt});
  f.reset(0.0);
  double peak = 0;
  for (int k = 0; k < 5000; ++k) peak = std::max(peak, f.step(1.0));
  const double expected = 1.0 + std::exp(-zeta * std::numbers::pi / std::sqrt(1.0 - zeta * zeta));
  EXPECT_NEAR(peak, expected, 1e-4);
}

TEST(SecondOrderLowPass, ImplementsItsDifferenceEquation) {
  const double w = 3.0, zeta = 0.8, dt = 0.05;
  SecondOrderLowPass f({w, zeta, dt});
  f.reset(0.0);
  const double b = dt * dt * w * w;
  const double a2 = b + 4.0 + 4.0 * zeta * w * dt, a1 = 2.0 * b - 8.0;
  const double a0 = b + 4.0 - 4.0 * zeta * w * dt;
  const double x[] = {1.0, 0.5, -2.0, 3.0, 0.0};
  double x1 = 0, x2 = 0, y1 = 0, y2 = 0;
  for (double xk : x) {
    const double y = (b * (xk + 2.0 * x1 + x2) - a1 * y1 - a0 * y2) / a2;
    EXPECT_NEAR(f.step(xk), y, 1e-14);
    x2 = x1;
    x1 = xk;
    y2 = y1;
    y1 = y;
  }
}

TEST(SecondOrderLowPass, ResetPutsItAtRest) {
  SecondOrderLowPass f({1.5, 0.7, 0.05});
  f.reset(42.0);
  // At rest to rounding: (4 b - a1 - a0) / a2 is 1 only to within a few ulps, so the output
  // creeps by about 1e-14 of its value a step.
  for (int k = 0; k < 100; ++k) EXPECT_NEAR(f.step(42.0), 42.0, 42.0 * 1e-12);
}

TEST(SecondOrderLowPass, RejectsBadParameters) {
  EXPECT_THROW(SecondOrderLowPass({0.0, 0.7, 0.05}), std::invalid_argument);
  EXPECT_THROW(SecondOrderLowPass({1.0, -0.1, 0.05}), std::invalid_argument);
  EXPECT_THROW(SecondOrderLowPass({1.0, 0.7, 0.0}), std::invalid_argument);
}

TEST(FirstOrderLowPass, StepResponseFollowsTheContinuousFilter) {
  const double w = 4.0, dt = 1e-3;
  FirstOrderLowPass f({w, dt});
  f.reset(0.0);
  double worst = 0;
  for (int k = 1; k <= 5000; ++k) {
    const double y = f.step(1.0);
    worst = std::max(worst, std::abs(y - (1.0 - std::exp(-w * (k - 0.5) * dt))));
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(FirstOrderLowPass, ReachesOneMinusOneOverEAtItsTimeConstant) {
  const double w = 2.0, dt = 1e-4;
  FirstOrderLowPass f({w, dt});
  f.reset(0.0);
  const int steps = static_cast<int>(std::lround(1.0 / (w * dt)));
  double y = 0;
  for (int k = 0; k < steps; ++k) y = f.step(1.0);
  EXPECT_NEAR(y, 1.0 - std::exp(-1.0), 1e-4);
}

TEST(FirstOrderLowPass, ResetPutsItAtRestAndRejectsBadParameters) {
  FirstOrderLowPass f({0.5, 0.05});
  f.reset(-3.0);
  for (int k = 0; k < 50; ++k) EXPECT_NEAR(f.step(-3.0), -3.0, 1e-13);
  EXPECT_THROW(FirstOrderLowPass({0.0, 0.05}), std::invalid_argument);
  EXPECT_THROW(FirstOrderLowPass({1.0, -1.0}), std::invalid_argument);
}

}  // namespace
