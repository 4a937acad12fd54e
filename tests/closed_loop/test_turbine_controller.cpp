// TurbineController: validation of the references, and the thrust estimate against the plant.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <ostream>
#include <string>

#include "farmsim/lib/simulation.h"
#include "paths.h"
#include "plant/farm_plant.h"
#include "turbine_agent/control/turbine_controller.h"

using namespace farm;

namespace {
constexpr double kDt = 0.05;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

struct Dtu {
  core::TurbineConfig turbine = core::load_turbine_config(test::config("turbines/dtu10mw.yaml"));
  control::ControllerConfig cfg =
      control::load_controller_config(test::config("controllers/dtu10mw.yaml"), turbine);
  plant::TurbineDynamics dynamics{turbine};

  plant::SteadyState trim(double wind) const {
    const control::BaselineController b(cfg, turbine, kDt);
    return plant::trim(dynamics, sim::baseline_operating_law(b), wind);
  }
};

control::TurbineMeasurement measurement(const plant::TurbineOutputs& y) {
  return {y.rotor_speed_rad_s, y.generator_speed_rad_s, y.generator_torque_n_m, y.pitch_rad,
          y.electrical_power_w};
}

// A controller at the 9 m/s greedy steady state that has accepted P_ref = 5 MW, F_ref = 600 kN.
struct Started {
  Dtu d;
  plant::SteadyState st = d.trim(9.0);
  control::TurbineMeasurement m = measurement(st.outputs);
  control::TurbineController c{d.cfg, d.turbine, kDt};
  Started() {
    c.initialise(m, 9.0);
    const auto out = c.step(m, {5.0e6, 600.0e3});
    EXPECT_EQ(out.power_reference_w, 5.0e6);
    EXPECT_EQ(out.thrust_limit_n, 600.0e3);
    EXPECT_EQ(c.rejected_references(), 0);
    EXPECT_TRUE(c.take_events().empty());
  }
};

void expect_same_value(double got, double expected) {
  if (std::isnan(expected)) {
    EXPECT_TRUE(std::isnan(got));
  } else {
    EXPECT_EQ(got, expected);
  }
}
}  // namespace

class TurbineControllerBadPower : public ::testing::TestWithParam<double> {};

TEST_P(TurbineControllerBadPower, IsRejectedCountedReportedAndTheLastValidKept) {
  const double bad = GetParam();
  Started s;
  // A bad P_ref with a new valid F_ref: P_ref keeps 5 MW, the new limit is taken.
  const auto out = s.c.step(s.m, {bad, 550.0e3});
  EXPECT_EQ(out.power_reference_w, 5.0e6);
  EXPECT_EQ(out.thrust_limit_n, 550.0e3);
  EXPECT_TRUE(std::isfinite(out.demanded_power_w));
  EXPECT_LE(out.demanded_power_w, 5.0e6);
  EXPECT_EQ(s.c.rejected_references(), 1);
  const auto events = s.c.take_events();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].step, 1);  // the second call of step()
  EXPECT_NE(events[0].what.find("power"), std::string::npos) << events[0].what;
  expect_same_value(events[0].value, bad);
  EXPECT_TRUE(s.c.take_events().empty());  // taken once
  // Still held on the next bad one, and a later valid one is taken again.
  EXPECT_EQ(s.c.step(s.m, {bad, 550.0e3}).power_reference_w, 5.0e6);
  EXPECT_EQ(s.c.rejected_references(), 2);
  ASSERT_EQ(s.c.take_events().size(), 1u);
  EXPECT_EQ(s.c.step(s.m, {4.0e6, 550.0e3}).power_reference_w, 4.0e6);
  EXPECT_EQ(s.c.rejected_references(), 2);
  EXPECT_TRUE(s.c.take_events().empty());
}

INSTANTIATE_TEST_SUITE_P(TurbineControllerPowerRefs, TurbineControllerBadPower,
                         ::testing::Values(kNan, -1.0, -5.0e6, kInf, -kInf));

class TurbineControllerBadLimit : public ::testing::TestWithParam<double> {};

TEST_P(TurbineControllerBadLimit, IsRejectedCountedReportedAndTheLastValidKept) {
  const double bad = GetParam();
  Started s;
  const auto out = s.c.step(s.m, {4.5e6, bad});
  EXPECT_EQ(out.thrust_limit_n, 600.0e3);
  EXPECT_EQ(out.power_reference_w, 4.5e6);
  EXPECT_EQ(s.c.rejected_references(), 1);
  const auto events = s.c.take_events();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].step, 1);
  EXPECT_NE(events[0].what.find("thrust"), std::string::npos) << events[0].what;
  expect_same_value(events[0].value, bad);
  EXPECT_EQ(s.c.step(s.m, {4.5e6, 580.0e3}).thrust_limit_n, 580.0e3);
  EXPECT_EQ(s.c.rejected_references(), 1);
}

INSTANTIATE_TEST_SUITE_P(TurbineControllerThrustLimits, TurbineControllerBadLimit,
                         ::testing::Values(kNan, 0.0, -0.0, -1.0, -kInf));

TEST(TurbineController, BothReferencesBadGiveTwoEventsAtTheirStep) {
  Started s;
  for (int k = 0; k < 3; ++k) s.c.step(s.m, {5.0e6, 600.0e3});
  const auto out = s.c.step(s.m, {kNan, -1.0});
  EXPECT_EQ(out.power_reference_w, 5.0e6);
  EXPECT_EQ(out.thrust_limit_n, 600.0e3);
  EXPECT_EQ(s.c.rejected_references(), 2);
  const auto events = s.c.take_events();
  ASSERT_EQ(events.size(), 2u);
  for (const auto& e : events) {
    EXPECT_EQ(e.step, 4);
    EXPECT_FALSE(e.what.empty());
  }
}

TEST(TurbineController, InfiniteThrustLimitMeansNoLimit) {
  Started s;
  control::TurbineControllerOutputs out;
  // The feed-forward that the 600 kN limit started releases through its filter (at least 1 % of
  // P_c a second): well within 100 s.
  for (int k = 0; k < 2000; ++k) out = s.c.step(s.m, {5.0e6, kInf});
  EXPECT_EQ(s.c.rejected_references(), 0);
  EXPECT_TRUE(s.c.take_events().empty());
  EXPECT_EQ(out.thrust_limit_n, kInf);
  EXPECT_EQ(out.u_w, 0.0);
  EXPECT_EQ(out.demanded_power_w, 5.0e6);
  EXPECT_EQ(out.mode, control::SwitchingThrustController::Mode::kPowerTracking);
  // Whereas a finite limit below the thrust (about 1 MN at 9 m/s greedy) closes the loop.
  out = s.c.step(s.m, {5.0e6, 400.0e3});
  EXPECT_EQ(out.mode, control::SwitchingThrustController::Mode::kThrustTracking);
  EXPECT_GT(out.u_w, 0.0);
}

class TurbineControllerThrust : public ::testing::TestWithParam<double> {};

TEST_P(TurbineControllerThrust, EstimateEqualsPlantThrustAtTrim) {
  const double v = GetParam();
  const Dtu d;
  const auto st = d.trim(v);
  control::TurbineController c(d.cfg, d.turbine, kDt);
  c.initialise(measurement(st.outputs), v);
  // Closed loop on the plant for 30 s: the estimate stays on the true thrust.
  plant::FarmPlant plant({d.dynamics}, {core::make_constant(v)});
  plant.reset(0.0, {st.x.begin(), st.x.end()});
  for (int k = 0; k <= 600; ++k) {
    const auto y = plant.outputs(0);
    const auto out = c.step(measurement(y), {d.turbine.generator.rated_power_w, kInf});
    ASSERT_NEAR(out.thrust_estimate_n / y.aero.thrust_n, 1.0, 0.01) << v << " m/s, step " << k;
    ASSERT_NEAR(out.wind_estimate_m_s, v, 0.01 * v);
    plant.set_commands(0, out.pitch_command_rad, out.torque_command_n_m);
    plant.advance_to((k + 1) * kDt);
  }
}

INSTANTIATE_TEST_SUITE_P(TurbineControllerWinds, TurbineControllerThrust,
                         ::testing::Values(6.0, 9.0, 11.0, 14.0));

TEST(TurbineController, ConstrainedTrimHoldsTheThrustOnTheLimit) {
  const Dtu d;
  const double v = 9.0, p_ref = 5.0e6, limit = 450.0e3;
  control::TurbineController c(d.cfg, d.turbine, kDt);
  const auto ct = sim::trim_closed_loop(d.dynamics, c, v, p_ref, limit);
  ASSERT_GT(ct.u_w, 0.0);
  const double target = c.thrust_controller().thrust_target_n(limit);  // (1 - m) F_ref
  EXPECT_NEAR(ct.state.outputs.aero.thrust_n / target, 1.0, 1e-3);
  c.initialise(measurement(ct.state.outputs), v, ct.u_w);
  plant::FarmPlant plant({d.dynamics}, {core::make_constant(v)});
  plant.reset(0.0, {ct.state.x.begin(), ct.state.x.end()});
  for (int k = 0; k <= 1200; ++k) {
    const auto y = plant.outputs(0);
    const auto out = c.step(measurement(y), {p_ref, limit});
    ASSERT_EQ(out.mode, control::SwitchingThrustController::Mode::kThrustTracking) << k;
    ASSERT_NEAR(out.thrust_estimate_n / y.aero.thrust_n, 1.0, 0.01) << k;
    ASSERT_NEAR(y.aero.thrust_n / target, 1.0, 0.01) << k;
    ASSERT_NEAR(out.demanded_power_w / ct.demanded_power_w, 1.0, 0.01) << k;
    ASSERT_NEAR(y.electrical_power_w / ct.demanded_power_w, 1.0, 0.01) << k;
    plant.set_commands(0, out.pitch_command_rad, out.torque_command_n_m);
    plant.advance_to((k + 1) * kDt);
  }
  EXPECT_EQ(c.mode_switches(), 0);
}

TEST(TurbineController, ConstrainedTrimInStrongWindStartsItsSearchWhereTheFloorIsNotTrimmable) {
  // At 13.24 m/s the DTU 10 MW cannot hold its speed set-point at the 1 MW P_dem floor (the
  // pitch range cannot shed that much), yet 450 kN is met at a higher P_dem: the trim finds it.
  const Dtu d;
  const double v = 13.236287, limit = 450.0e3;
  control::TurbineController c(d.cfg, d.turbine, kDt);
  const double p_ref = d.turbine.generator.rated_power_w;
  const auto floor_law = sim::operating_law(c.regulator(), c.minimum_demanded_power_w());
  EXPECT_THROW(plant::trim(d.dynamics, floor_law, v), plant::NoOperatingPoint);
  const auto ct = sim::trim_closed_loop(d.dynamics, c, v, p_ref, limit);
  ASSERT_GT(ct.u_w, 0.0);
  EXPECT_GT(ct.demanded_power_w, c.minimum_demanded_power_w());
  const double target = c.thrust_controller().thrust_target_n(limit);
  EXPECT_NEAR(ct.state.outputs.aero.thrust_n / target, 1.0, 1e-3);
}

// Which measurement channel gets one NaN sample.
enum class Channel { kRotorSpeed, kGeneratorSpeed, kGeneratorTorque, kPitch };

void PrintTo(Channel c, std::ostream* os) {
  static const char* const names[] = {"rotor speed", "generator speed", "generator torque",
                                      "pitch"};
  *os << names[static_cast<int>(c)];
}

class TurbineControllerNanSample : public ::testing::TestWithParam<Channel> {};

TEST_P(TurbineControllerNanSample, DoesNotDisableTheThrustLoop) {
  // One non-finite measurement sample while the thrust limit is active: it is rejected (counted
  // in rejected_measurements, the estimator and regulator hold their last valid values), and the
  // loop keeps holding the thrust on the limit afterwards.
  const Dtu d;
  const double v = 9.0, p_ref = 5.0e6, limit = 450.0e3;
  control::TurbineController c(d.cfg, d.turbine, kDt);
  const auto ct = sim::trim_closed_loop(d.dynamics, c, v, p_ref, limit);
  c.initialise(measurement(ct.state.outputs), v, ct.u_w);
  plant::FarmPlant plant({d.dynamics}, {core::make_constant(v)});
  plant.reset(0.0, {ct.state.x.begin(), ct.state.x.end()});
  control::TurbineControllerOutputs out;
  for (int k = 0; k <= 2400; ++k) {
    const auto y = plant.outputs(0);
    auto m = measurement(y);
    if (k == 200) {
      switch (GetParam()) {
        case Channel::kRotorSpeed:
          m.rotor_speed_rad_s = kNan;
          break;
        case Channel::kGeneratorSpeed:
          m.generator_speed_rad_s = kNan;
          break;
        case Channel::kGeneratorTorque:
          m.generator_torque_n_m = kNan;
          break;
        case Channel::kPitch:
          m.pitch_rad = kNan;
          break;
      }
    }
    out = c.step(m, {p_ref, limit});
    ASSERT_TRUE(std::isfinite(out.pitch_command_rad)) << k;
    ASSERT_TRUE(std::isfinite(out.torque_command_n_m)) << k;
    plant.set_commands(0, out.pitch_command_rad, out.torque_command_n_m);
    plant.advance_to((k + 1) * kDt);
  }
  EXPECT_EQ(c.rejected_measurements(), 1);
  EXPECT_TRUE(std::isfinite(out.thrust_estimate_n));
  EXPECT_NEAR(out.u_w / ct.u_w, 1.0, 0.05);
  EXPECT_NEAR(plant.outputs(0).aero.thrust_n / c.thrust_controller().thrust_target_n(limit), 1.0,
              0.01);
}

INSTANTIATE_TEST_SUITE_P(TurbineControllerChannels, TurbineControllerNanSample,
                         ::testing::Values(Channel::kRotorSpeed, Channel::kGeneratorSpeed,
                                           Channel::kGeneratorTorque, Channel::kPitch),
                         [](const ::testing::TestParamInfo<Channel>& i) {
                           switch (i.param) {
                             case Channel::kRotorSpeed:
                               return std::string("RotorSpeed");
                             case Channel::kGeneratorSpeed:
                               return std::string("GeneratorSpeed");
                             case Channel::kGeneratorTorque:
                               return std::string("GeneratorTorque");
                             case Channel::kPitch:
                               return std::string("Pitch");
                           }
                           return std::string("Unknown");
                         });
