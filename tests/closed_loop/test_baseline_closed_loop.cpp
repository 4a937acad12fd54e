// The DTU 10 MW under its baseline controller, closed loop, on the shipped step scenario.
#include <gtest/gtest.h>

#include <cmath>

#include "farmsim/lib/simulation.h"
#include "paths.h"

using namespace farm;

namespace {
const sim::RunResult& step_run() {
  static const sim::RunResult r =
      sim::run_scenario(sim::load_scenario(test::config("scenarios/dtu10mw_step.yaml")),
                        sim::SeriesOutput::in_memory());
  return r;
}
}  // namespace

TEST(BaselineStep, AboveRatedSpeedAndPowerSettleAtRated) {
  const auto& ts = step_run().series;
  const auto& t = ts.column("Time_s");
  const auto& gen_rpm = ts.column("GenSpeed_rpm");
  const auto& p_kw = ts.column("GenPwr_kW");
  const double rated_rpm = 50.265 * 30 / M_PI;
  // The last 15 s of each above-rated level (12, 13, 14 m/s).
  for (double level_end : {420.0, 480.0, 540.0}) {
    int n = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] < level_end - 15 || t[i] > level_end) continue;
      ++n;
      EXPECT_NEAR(gen_rpm[i] / rated_rpm, 1.0, 0.02) << "t = " << t[i];
      EXPECT_NEAR(p_kw[i] / 1e4, 1.0, 0.02) << "t = " << t[i];
    }
    EXPECT_GT(n, 100);
  }
}

TEST(BaselineStep, PitchStaysWithinActuatorLimitsAndRate) {
  const auto s = sim::load_scenario(test::config("scenarios/dtu10mw_step.yaml"));
  const auto& ts = step_run().series;
  const auto& pitch = ts.column("BldPitch_deg");
  const auto& cmd = ts.column("BldPitchC_deg");
  const double min_deg = s.turbine.pitch.min_pitch_rad * 180 / M_PI;
  const double max_deg = s.turbine.pitch.max_pitch_rad * 180 / M_PI;
  const double rate_deg_s = s.turbine.pitch.max_rate_rad_s * 180 / M_PI;
  const double ctrl_rate_deg_s = s.controller.pitch.max_rate_rad_s * 180 / M_PI;
  const double dt = s.control_step_s;
  double peak = 0;
  for (std::size_t i = 0; i < pitch.size(); ++i) {
    ASSERT_GE(pitch[i], min_deg - 1e-6);
    ASSERT_LE(pitch[i], max_deg + 1e-6);
    ASSERT_GE(cmd[i], s.controller.pitch.fine_pitch_rad * 180 / M_PI - 1e-9);
    if (i > 0) {
      // Over one sample the mean rate of the actuator is bounded by its rate limit.
      ASSERT_LE(std::abs(pitch[i] - pitch[i - 1]) / dt, rate_deg_s * (1 + 1e-4)) << i;
      ASSERT_LE(std::abs(cmd[i] - cmd[i - 1]) / dt, ctrl_rate_deg_s * (1 + 1e-9)) << i;
    }
    peak = std::max(peak, pitch[i]);
  }
  EXPECT_GT(peak, 8.0);  // it did pitch (14 m/s needs about 10 degrees)
}

TEST(BaselineStep, NoNonFiniteValueInAnyChannel) {
  const auto& ts = step_run().series;
  for (std::size_t c = 0; c < ts.columns().size(); ++c) {
    for (double v : ts.columns()[c]) ASSERT_TRUE(std::isfinite(v)) << ts.names()[c];
  }
}

TEST(BaselineStep, StartsWithoutTransient) {
  const auto& ts = step_run().series;
  const auto& rpm = ts.column("RotSpeed_rpm");
  const auto& m = ts.column("TwrBsMyt_kNm");
  for (std::size_t i = 0; i < 1000; ++i) {  // the first 50 s, before the first step
    ASSERT_NEAR(rpm[i], rpm[0], 1e-6 * rpm[0]);
    ASSERT_NEAR(m[i], m[0], 1e-6 * m[0]);
  }
}

TEST(BaselineStep, BelowRatedPowerFollowsTheTrim) {
  // At the end of the 9 m/s level the closed loop has settled on the trimmed operating point.
  const auto s = sim::load_scenario(test::config("scenarios/dtu10mw_step.yaml"));
  control::BaselineController c(s.controller, s.turbine, s.control_step_s);
  const auto st =
      plant::trim(plant::TurbineDynamics(s.turbine), sim::baseline_operating_law(c), 9.0);
  const auto& ts = step_run().series;
  const std::size_t i = static_cast<std::size_t>(std::lround(239.95 / s.control_step_s));
  EXPECT_NEAR(ts.column("Time_s")[i], 239.95, 1e-9);
  EXPECT_NEAR(ts.column("GenPwr_kW")[i], st.outputs.electrical_power_w * 1e-3,
              2e-3 * st.outputs.electrical_power_w * 1e-3);
}
