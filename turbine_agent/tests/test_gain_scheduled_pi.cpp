// GainScheduledPi (turbine_agent/control/gain_scheduled_pi.h): gains interpolated over the
// scheduling pitch and held flat outside, the PI law, the integrator clamp (no wind-up), the
// bumpless reset and the parameter checks.
#include <gtest/gtest.h>

#include <stdexcept>

#include "turbine_agent/control/gain_scheduled_pi.h"

namespace {

using farm::control::GainScheduledPi;

GainScheduledPi::Parameters schedule() {
  GainScheduledPi::Parameters p;
  p.schedule_pitch_rad = {0.0, 0.1, 0.3};
  p.kp_s = {-0.02, -0.01, -0.004};
  p.ki = {-0.008, -0.004, -0.001};
  p.min_output_rad = 0.0;
  p.max_output_rad = 1.5;
  p.dt_s = 0.05;
  return p;
}

TEST(GainScheduledPi, InterpolatesTheGainsLinearlyBetweenNodes) {
  const GainScheduledPi pi(schedule());
  EXPECT_DOUBLE_EQ(pi.kp(0.1), -0.01);
  EXPECT_DOUBLE_EQ(pi.ki(0.3), -0.001);
  EXPECT_NEAR(pi.kp(0.05), -0.015, 1e-15);
  EXPECT_NEAR(pi.kp(0.2), -0.007, 1e-15);
  EXPECT_NEAR(pi.ki(0.15), -0.004 + 0.25 * (-0.001 + 0.004), 1e-15);
}

TEST(GainScheduledPi, HoldsTheGainsFlatOutsideTheSchedule) {
  const GainScheduledPi pi(schedule());
  EXPECT_DOUBLE_EQ(pi.kp(-0.2), -0.02);
  EXPECT_DOUBLE_EQ(pi.ki(-0.2), -0.008);
  EXPECT_DOUBLE_EQ(pi.kp(0.9), -0.004);
  EXPECT_DOUBLE_EQ(pi.ki(0.9), -0.001);
}

TEST(GainScheduledPi, IsProportionalPlusIntegral) {
  GainScheduledPi pi(schedule());
  pi.reset(0.2);
  // ROSCO's sign: a speed above the reference (e < 0) with negative gains pitches to feather.
  const double e = -1.0, theta_s = 0.1;
  double integrator = 0.2;
  for (int k = 0; k < 5; ++k) {
    integrator += 0.05 * pi.ki(theta_s) * e;
    EXPECT_NEAR(pi.step(e, theta_s), pi.kp(theta_s) * e + integrator, 1e-15);
    EXPECT_NEAR(pi.state().integrator_rad, integrator, 1e-15);
  }
}

TEST(GainScheduledPi, ClampsTheIntegratorSoItDoesNotWindUp) {
  GainScheduledPi pi(schedule());
  pi.reset(0.0);
  // Below rated: the speed is under the reference (e > 0), so the command wants to go below
  // fine pitch; the output and the integrator both stay at the lower limit.
  for (int k = 0; k < 1000; ++k) EXPECT_EQ(pi.step(5.0, 0.0), 0.0);
  EXPECT_EQ(pi.state().integrator_rad, 0.0);
  // The first step of an overspeed leaves the limit at once: nothing to unwind.
  EXPECT_GT(pi.step(-1.0, 0.0), 0.0);
  // And the upper limit the same way.
  pi.reset(1.5);
  for (int k = 0; k < 1000; ++k) EXPECT_EQ(pi.step(-50.0, 0.3), 1.5);
  EXPECT_EQ(pi.state().integrator_rad, 1.5);
  EXPECT_LT(pi.step(10.0, 0.3), 1.5);
}

TEST(GainScheduledPi, ResetIsBumpless) {
  GainScheduledPi pi(schedule());
  pi.reset(0.37);
  EXPECT_DOUBLE_EQ(pi.step(0.0, 0.2), 0.37);
}

TEST(GainScheduledPi, RejectsBadParameters) {
  auto p = schedule();
  p.kp_s.pop_back();
  EXPECT_THROW(GainScheduledPi{p}, std::invalid_argument);
  p = schedule();
  p.schedule_pitch_rad = {0.0, 0.2, 0.2};
  EXPECT_THROW(GainScheduledPi{p}, std::invalid_argument);
  p = schedule();
  p.max_output_rad = p.min_output_rad;
  EXPECT_THROW(GainScheduledPi{p}, std::invalid_argument);
  p = schedule();
  p.dt_s = 0.0;
  EXPECT_THROW(GainScheduledPi{p}, std::invalid_argument);
  p = schedule();
  p.schedule_pitch_rad.clear();
  p.kp_s.clear();
  p.ki.clear();
  EXPECT_THROW(GainScheduledPi{p}, std::invalid_argument);
}

}  // namespace
