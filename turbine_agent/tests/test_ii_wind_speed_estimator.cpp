// The I&I wind-speed estimator on the DTU 10 MW plant, closed loop with the baseline behaviour of
// the TurbineController (no thrust limit, P_ref = rated).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <tuple>

#include "paths.h"
#include "plant/farm_plant.h"
#include "plant/node/closed_loop_trim.h"
#include "turbine_agent/control/turbine_controller.h"

using namespace farm;

namespace {
constexpr double kDt = 0.05;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Dtu {
  core::TurbineConfig turbine = core::load_turbine_config(test::config("turbines/dtu10mw.yaml"));
  control::ControllerConfig cfg =
      control::load_controller_config(test::config("controllers/dtu10mw.yaml"), turbine);
  plant::TurbineDynamics dynamics{turbine};

  plant::SteadyState trim(double wind) const {
    const control::BaselineController b(cfg, turbine, kDt);
    return plant::trim(dynamics, sim::baseline_operating_law(b), wind);
  }
  control::IiWindSpeedEstimator estimator() const {
    return control::IiWindSpeedEstimator(
        {cfg.wind_estimator.gamma_m_rad, cfg.wind_estimator.beta_m_rad_s, turbine.rotor.radius_m,
         turbine.air_density_kg_m3, turbine.drivetrain_inertia_kg_m2(),
         turbine.drivetrain.gearbox_ratio, kDt, 50.0, turbine.performance});
  }
};

control::TurbineMeasurement measure(const plant::FarmPlant& p) {
  const auto y = p.outputs(0);
  return {y.rotor_speed_rad_s, y.generator_speed_rad_s, y.generator_torque_n_m, y.pitch_rad,
          y.electrical_power_w};
}

struct Sample {
  double t, wind_true, wind_estimate;
};

// Trims at wind(0), runs the TurbineController (P_ref rated, no thrust limit) on the plant with
// the estimator started at wind(0) + offset, and records the estimate against the true wind.
std::vector<Sample> run(const Dtu& d, const core::SignalPtr& wind, double offset,
                        double duration_s) {
  const auto st = d.trim(wind->at(0.0));
  plant::FarmPlant plant({d.dynamics}, {wind});
  plant.reset(0.0, {st.x.begin(), st.x.end()});
  control::TurbineController c(d.cfg, d.turbine, kDt);
  c.initialise(measure(plant), wind->at(0.0) + offset);
  std::vector<Sample> out;
  const long steps = std::lround(duration_s / kDt);
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * kDt;
    const auto u = c.step(measure(plant), {d.turbine.generator.rated_power_w, kInf});
    EXPECT_EQ(u.u_w, 0.0);
    out.push_back({t, plant.wind_m_s(0), u.wind_estimate_m_s});
    plant.set_commands(0, u.pitch_command_rad, u.torque_command_n_m);
    if (k < steps) plant.advance_to(static_cast<double>(k + 1) * kDt);
  }
  EXPECT_EQ(c.rejected_measurements(), 0);
  return out;
}
}  // namespace

class IiSteadyWind : public ::testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(IiSteadyWind, ConvergesFromAnOffsetStart) {
  const auto [wind, offset] = GetParam();
  const Dtu d;
  const auto s = run(d, core::make_constant(wind), offset, 120.0);
  EXPECT_NEAR(s.front().wind_estimate, wind + offset, 0.05 * std::abs(offset));
  // From 30 s on: within 2 % of the rotor-effective wind (tower at rest: the free wind).
  double worst = 0;
  for (const auto& x : s) {
    if (x.t >= 30.0) worst = std::max(worst, std::abs(x.wind_estimate - x.wind_true));
  }
  EXPECT_LT(worst, 0.02 * wind) << wind << " m/s, start " << wind + offset;
  // The estimator's model is the plant's (same Cp table, inertia, gearbox): no bias at the end.
  EXPECT_LT(std::abs(s.back().wind_estimate - wind), 1e-3 * wind);
}

INSTANTIATE_TEST_SUITE_P(IiWinds, IiSteadyWind,
                         ::testing::Combine(::testing::Values(5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0),
                                            ::testing::Values(-1.0, 1.0)));

TEST(IiWindSpeedEstimator, TracksAWindStepWithin30s) {
  const Dtu d;
  const double t_step = 20.0;
  const auto s = run(d, core::make_steps(8.0, {t_step}, {9.0}), 0.0, t_step + 90.0);
  bool moved = false;
  for (const auto& x : s) {
    if (x.t < t_step) {
      ASSERT_NEAR(x.wind_estimate, 8.0, 0.02 * 8.0) << x.t;
    } else if (x.t < t_step + 5.0) {
      moved = moved || x.wind_estimate > 8.5;
    } else if (x.t >= t_step + 30.0) {
      ASSERT_NEAR(x.wind_estimate, 9.0, 0.02 * 9.0) << x.t;
    }
  }
  // It does not just drift there: it follows the step within a few seconds.
  EXPECT_TRUE(moved);
}

TEST(IiWindSpeedEstimator, RejectsNonFiniteOrNonPhysicalInputsAndHolds) {
  const Dtu d;
  const auto st = d.trim(9.0);
  auto e = d.estimator();
  const control::IiWindSpeedEstimator::Inputs good{
      st.outputs.rotor_speed_rad_s, st.outputs.generator_torque_n_m, st.outputs.pitch_rad};
  e.initialise(8.5, good.rotor_speed_rad_s);
  for (int k = 0; k < 20; ++k) e.step(good);
  const auto before = e.state();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const control::IiWindSpeedEstimator::Inputs bad[] = {
      {nan, good.generator_torque_n_m, good.pitch_rad},
      {good.rotor_speed_rad_s, nan, good.pitch_rad},
      {good.rotor_speed_rad_s, good.generator_torque_n_m, nan},
      {kInf, good.generator_torque_n_m, good.pitch_rad},
      {0.0, good.generator_torque_n_m, good.pitch_rad},
      {-1.0, good.generator_torque_n_m, good.pitch_rad},
      // A torque so large the estimate would leave (0, max]: held as well.
      {good.rotor_speed_rad_s, -1e12, good.pitch_rad},
  };
  long n = 0;
  for (const auto& in : bad) {
    ++n;
    EXPECT_EQ(e.step(in), before.wind_m_s) << n;
    EXPECT_EQ(e.state().rejected_inputs, before.rejected_inputs + n);
    EXPECT_EQ(e.state().wind_m_s, before.wind_m_s);
    EXPECT_EQ(e.state().omega_hat_rad_s, before.omega_hat_rad_s);
    EXPECT_EQ(e.state().error_integral_rad, before.error_integral_rad);
  }
  // Valid inputs continue from the held state.
  const double next = e.step(good);
  EXPECT_NE(next, before.wind_m_s);
  EXPECT_NEAR(next, before.wind_m_s, 0.05);
  EXPECT_EQ(e.state().rejected_inputs, n);
}

TEST(IiWindSpeedEstimator, NanMeasurementInClosedLoopIsCountedAndHeld) {
  // The controller replaces a non-finite channel by its last valid value: the step with a NaN
  // rotor speed must be bit-identical to a twin's step with the last valid measurement.
  const Dtu d;
  const auto st = d.trim(9.0);
  control::TurbineController c(d.cfg, d.turbine, kDt);
  control::TurbineController twin(d.cfg, d.turbine, kDt);
  const control::TurbineMeasurement m{
      st.outputs.rotor_speed_rad_s, st.outputs.generator_speed_rad_s,
      st.outputs.generator_torque_n_m, st.outputs.pitch_rad, st.outputs.electrical_power_w};
  c.initialise(m, 8.7);
  twin.initialise(m, 8.7);
  const control::TurbineReferences r{d.turbine.generator.rated_power_w, kInf};
  for (int k = 0; k < 10; ++k) c.step(m, r), twin.step(m, r);
  auto bad = m;
  bad.rotor_speed_rad_s = std::numeric_limits<double>::quiet_NaN();
  const auto out = c.step(bad, r);
  const auto expected = twin.step(m, r);
  EXPECT_EQ(out.wind_estimate_m_s, expected.wind_estimate_m_s);
  EXPECT_EQ(out.pitch_command_rad, expected.pitch_command_rad);
  EXPECT_EQ(out.torque_command_n_m, expected.torque_command_n_m);
  EXPECT_EQ(c.rejected_measurements(), 1);
  EXPECT_EQ(twin.rejected_measurements(), 0);
  EXPECT_TRUE(std::isfinite(out.thrust_estimate_n));
  EXPECT_EQ(c.step(m, r).wind_estimate_m_s, twin.step(m, r).wind_estimate_m_s);  // resumes
  EXPECT_EQ(c.rejected_measurements(), 1);
}

TEST(IiWindSpeedEstimator, TorqueSensitivityIsPositiveAndMatchesThePlant) {
  const Dtu d;
  const auto e = d.estimator();
  for (double v : {5.0, 7.0, 9.0, 11.0, 14.0}) {
    const auto st = d.trim(v);
    const double w = st.outputs.rotor_speed_rad_s, pitch = st.outputs.pitch_rad;
    const double kv = e.torque_sensitivity_n_m_per_m_s(v, w, pitch);
    EXPECT_GT(kv, 0.0) << v;
    // The estimator's torque model is the plant's aerodynamics.
    const double tau_plant = d.dynamics.aero(w, pitch, v).aero_torque_n_m;
    EXPECT_NEAR(e.aero_torque_n_m(v, w, pitch), tau_plant, 1e-9 * tau_plant) << v;
    const double h = 0.01;
    const double kv_plant = (d.dynamics.aero(w, pitch, v + h).aero_torque_n_m -
                             d.dynamics.aero(w, pitch, v - h).aero_torque_n_m) /
                            (2 * h);
    EXPECT_NEAR(kv / kv_plant, 1.0, 0.01) << v;
  }
}
