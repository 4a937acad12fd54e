// Trim: the steady state of the DTU 10 MW under its baseline controller.
#include <gtest/gtest.h>

#include <cmath>

#include "paths.h"
#include "plant/node/closed_loop_trim.h"
#include "plant/trim/steady_state.h"

using namespace farm;

namespace {
struct Dtu {
  core::TurbineConfig turbine = core::load_turbine_config(test::config("turbines/dtu10mw.yaml"));
  control::ControllerConfig controller_cfg =
      control::load_controller_config(test::config("controllers/dtu10mw.yaml"), turbine);
  control::BaselineController controller{controller_cfg, turbine, 0.05};
  plant::TurbineDynamics dynamics{turbine};
};
}  // namespace

class TrimAtWind : public ::testing::TestWithParam<double> {};

TEST_P(TrimAtWind, AllDerivativesVanish) {
  Dtu d;
  const double v = GetParam();
  const auto st = plant::trim(d.dynamics, sim::baseline_operating_law(d.controller), v);
  double xdot[plant::TurbineState::kSize];
  d.dynamics.derivatives(st.x.data(), st.inputs, xdot);
  const auto scale = d.dynamics.derivative_scales();
  for (int i = 0; i < plant::TurbineState::kSize; ++i) {
    EXPECT_LT(std::abs(xdot[i]) / scale[i], 1e-6) << "state " << i << " at " << v << " m/s";
  }
  // The controller, initialised there, commands exactly what holds the plant there.
  d.controller.initialise(st.outputs.generator_speed_rad_s, st.inputs.pitch_command_rad,
                          st.inputs.torque_command_n_m);
  const auto u = d.controller.step({st.outputs.generator_speed_rad_s});
  EXPECT_NEAR(u.pitch_command_rad, st.inputs.pitch_command_rad, 1e-9);
  EXPECT_NEAR(u.torque_command_n_m, st.inputs.torque_command_n_m,
              1e-9 * st.inputs.torque_command_n_m);
}

INSTANTIATE_TEST_SUITE_P(Dtu10mw, TrimAtWind, ::testing::Values(6.0, 9.0, 14.0));

TEST(Trim, RegionTwoRunsAtTheTargetTipSpeedRatio) {
  Dtu d;
  const double v = 9.0;
  const auto st = plant::trim(d.dynamics, sim::baseline_operating_law(d.controller), v);
  // The K omega^2 law holds lambda where K = 1/2 rho pi R^5 Cp_max / (lambda^3 N^3).
  const double fine = d.controller_cfg.pitch.fine_pitch_rad;
  const auto& perf = *d.turbine.performance;
  double cp_max = 0;
  for (double tsr = perf.tsr_min(); tsr <= perf.tsr_max(); tsr += 0.001)
    cp_max = std::max(cp_max, perf.cp(fine, tsr));
  const double r = d.turbine.rotor.radius_m, n = d.turbine.drivetrain.gearbox_ratio;
  const double k = d.controller_cfg.torque.region2_gain_n_m_s2;
  const double lambda_target = std::cbrt(0.5 * d.turbine.air_density_kg_m3 * M_PI * std::pow(r, 5) *
                                         cp_max / (k * n * n * n));
  EXPECT_FALSE(st.pitching);
  EXPECT_NEAR(st.outputs.aero.tip_speed_ratio, lambda_target, 0.3);
  const double p_expected = 0.5 * d.turbine.air_density_kg_m3 * M_PI * r * r * v * v * v *
                            perf.cp(fine, lambda_target) *
                            d.turbine.drivetrain.generator_efficiency;
  EXPECT_NEAR(st.outputs.electrical_power_w / p_expected, 1.0, 0.03);
}

TEST(Trim, AboveRatedHoldsRatedSpeedAndPower) {
  Dtu d;
  const auto st = plant::trim(d.dynamics, sim::baseline_operating_law(d.controller), 16.0);
  EXPECT_TRUE(st.pitching);
  EXPECT_NEAR(st.outputs.generator_speed_rad_s,
              d.controller_cfg.pitch.setpoint_generator_speed_rad_s, 1e-9);
  EXPECT_NEAR(st.outputs.electrical_power_w, d.turbine.generator.rated_power_w, 1.0);
  EXPECT_GT(st.outputs.pitch_rad, d.controller_cfg.pitch.fine_pitch_rad + 0.05);
}

TEST(Trim, ThrustPeaksNearRatedWind) {
  Dtu d;
  const auto law = sim::baseline_operating_law(d.controller);
  const double t9 = plant::trim(d.dynamics, law, 9.0).outputs.aero.thrust_n;
  const double t11 = plant::trim(d.dynamics, law, 11.0).outputs.aero.thrust_n;
  const double t16 = plant::trim(d.dynamics, law, 16.0).outputs.aero.thrust_n;
  EXPECT_GT(t11, t9);
  EXPECT_GT(t11, t16);
}
