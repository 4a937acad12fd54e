// The down-regulator's placed pitch gains: at a point where the caps do not bind, the linearised
// speed loop s^2 + (b N K_P - a) s + b N K_I has the configured damping and frequency.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "core/config/config_error.h"
#include "paths.h"
#include "scratch_dir.h"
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

namespace {
// The shipped NREL 5 MW's speed loop: ROSCO's zeta 0.7, w_n 0.6 rad/s through its 1.5708 rad/s
// speed filter and its 1 Hz actuator, a 0.05 s step.
control::OperatingPointPitchGains::Parameters nrel_loop(double min_pm_deg) {
  const auto turbine = core::load_turbine_config(test::config("turbines/nrel5mw.yaml"));
  control::OperatingPointPitchGains::Parameters p{turbine.rotor.radius_m,
                                                  turbine.air_density_kg_m3,
                                                  turbine.drivetrain_inertia_kg_m2(),
                                                  turbine.drivetrain.gearbox_ratio,
                                                  turbine.drivetrain.generator_efficiency,
                                                  0.7,
                                                  0.6,
                                                  1.0,
                                                  1.0,
                                                  turbine.performance};
  p.speed_filter_corner_rad_s = 1.5708;
  p.speed_filter_damping_ratio = 0.7;
  p.actuator_natural_frequency_rad_s = turbine.pitch.natural_frequency_rad_s;
  p.actuator_damping_ratio = turbine.pitch.damping_ratio;
  p.step_s = 0.05;
  p.min_phase_margin_deg = min_pm_deg;
  return p;
}
}  // namespace

TEST(OperatingPointPitchGains, TheSpeedFilterLeavesThePlacedLoopNoMarginAtTheConfiguredFrequency) {
  const auto p = nrel_loop(0.0);
  // With no lags the PI on J s has PM atan(2 zeta r) at r = w_c / w_n = 1.543: 65.2 deg.
  auto ideal = p;
  ideal.speed_filter_corner_rad_s = ideal.actuator_natural_frequency_rad_s = ideal.step_s = 0;
  EXPECT_NEAR(control::OperatingPointPitchGains::placed_phase_margin_deg(ideal, 0.7, 0.6), 65.2,
              0.2);
  // The filter's and the actuator's lag take it all at 0.6 rad/s.
  EXPECT_LT(std::abs(control::OperatingPointPitchGains::placed_phase_margin_deg(p, 0.7, 0.6)), 5.0);
  // min_phase_margin_deg 0 places what is configured.
  EXPECT_DOUBLE_EQ(control::OperatingPointPitchGains(p).placed_natural_frequency_rad_s(), 0.6);
}

TEST(OperatingPointPitchGains, LowersTheFrequencyToKeepThePhaseMargin) {
  const auto p = nrel_loop(30.0);
  const control::OperatingPointPitchGains g(p);
  const double wn = g.placed_natural_frequency_rad_s();
  EXPECT_GT(wn, 0.25);
  EXPECT_LT(wn, 0.40);
  EXPECT_NEAR(control::OperatingPointPitchGains::placed_phase_margin_deg(p, 0.7, wn), 30.0, 0.05);
  // The gains place w_n' (caps not binding at this point).
  const auto k = g.gains({9.0, 0.93, 7.0 * M_PI / 180, 1.58e6});
  EXPECT_NEAR(std::sqrt(k.b_per_s2 * p.gearbox_ratio * k.ki), wn, 1e-9);
  // A margin that no frequency gives is refused.
  EXPECT_THROW(control::OperatingPointPitchGains(nrel_loop(85.0)), std::invalid_argument);
}

TEST(OperatingPointPitchGains, AMarginNoFrequencyKeepsIsABadConfigNamingTheKey) {
  // zeta 0.7 keeps at most 65.2 deg as w_n -> 0; at 1 % of w_n under the lags, 64.5 deg.
  test::ScratchDir dir("pitch_gains");
  const auto turbine = core::load_turbine_config(test::config("turbines/nrel5mw.yaml"));
  std::ifstream in(test::config("controllers/nrel5mw.yaml"));
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const auto at = yaml.find("min_phase_margin_deg: 30");
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, 24, "min_phase_margin_deg: 70");
  const auto file = dir.path() / "controller.yaml";
  test::write_file(file, yaml);
  try {
    control::load_controller_config(file, turbine);
    ADD_FAILURE() << "expected a config error";
  } catch (const core::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("down_regulator.pitch_gains.min_phase_margin_deg"), std::string::npos)
        << what;
    EXPECT_NE(what.find("controller.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("below 64.4 deg"), std::string::npos) << what;
  }
}
