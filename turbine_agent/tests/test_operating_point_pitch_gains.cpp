// The down-regulator's placed pitch gains: at a point where the caps do not bind, the linearised
// speed loop s^2 + (b N K_P - a) s + b N K_I has the configured damping and frequency.
#include <gtest/gtest.h>

#include <cmath>

#include "paths.h"
#include "turbine_agent/control/controller_config.h"
#include "turbine_agent/control/operating_point_pitch_gains.h"

using namespace farm;

namespace {
control::OperatingPointPitchGains make(double cap_factor = 100.0) {
  const auto turbine = core::load_turbine_config(test::config("turbines/dtu10mw.yaml"));
  return control::OperatingPointPitchGains(
      {turbine.rotor.radius_m, turbine.air_density_kg_m3, turbine.drivetrain_inertia_kg_m2(),
       turbine.drivetrain.gearbox_ratio, turbine.drivetrain.generator_efficiency, 0.8, 0.3,
       0.03 * cap_factor, 0.006 * cap_factor, turbine.performance});
}
}  // namespace

TEST(OperatingPointPitchGains, PlacesTheSpeedLoopPoles) {
  const auto g = make();
  const double n = g.parameters().gearbox_ratio;
  // 9 m/s, down-regulated to about 3 MW: pitch 8 deg, rotor 0.70 rad/s.
  const auto k = g.gains({9.0, 0.70, 8.0 * M_PI / 180, 3.0e6});
  ASSERT_LT(k.b_per_s2, 0.0);  // more pitch, less torque
  EXPECT_LT(k.kp_s, 0.0);
  EXPECT_LT(k.ki, 0.0);
  const double c1 = k.b_per_s2 * n * k.kp_s - k.a_per_s;
  const double c0 = k.b_per_s2 * n * k.ki;
  EXPECT_NEAR(std::sqrt(c0), 0.3, 1e-9);
  EXPECT_NEAR(c1 / (2 * std::sqrt(c0)), 0.8, 1e-9);
}

TEST(OperatingPointPitchGains, CapsHoldNearFinePitchWherePitchBarelyActs) {
  const auto g = make(1.0);
  const auto k = g.gains({9.0, 0.80, 0.75 * M_PI / 180, 5.0e6});
  EXPECT_GE(k.kp_s, -0.03);
  EXPECT_GE(k.ki, -0.006);
}

TEST(OperatingPointPitchGains, RejectsBadParameters) {
  const auto turbine = core::load_turbine_config(test::config("turbines/dtu10mw.yaml"));
  EXPECT_THROW(control::OperatingPointPitchGains({turbine.rotor.radius_m, 1.225, 1e8, 50, 1, 0.0,
                                                  0.3, 1, 1, turbine.performance}),
               std::invalid_argument);
  EXPECT_THROW(control::OperatingPointPitchGains(
                   {turbine.rotor.radius_m, 1.225, 1e8, 50, 1, 0.8, 0.3, 1, 1, nullptr}),
               std::invalid_argument);
}
