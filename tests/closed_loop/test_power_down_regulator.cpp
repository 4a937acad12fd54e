// PowerDownRegulator (APC-pitch down-regulation) on the DTU 10 MW: steady states, the speed
// reference, its identity with the baseline when greedy, and bumpless switching.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <vector>

#include "farmsim/lib/simulation.h"
#include "paths.h"
#include "plant/farm_plant.h"
#include "turbine_agent/control/baseline_controller.h"

using namespace farm;

namespace {
constexpr double kDt = 0.05;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Dtu {
  core::TurbineConfig turbine = core::load_turbine_config(test::config("turbines/dtu10mw.yaml"));
  control::ControllerConfig cfg =
      control::load_controller_config(test::config("controllers/dtu10mw.yaml"), turbine);
  plant::TurbineDynamics dynamics{turbine};
  control::PowerDownRegulator regulator{cfg, turbine, kDt};

  plant::SteadyState trim(double wind, double p_dem) const {
    return plant::trim(dynamics, sim::operating_law(regulator, p_dem), wind);
  }
};

struct Record {
  double t = 0;
  double p_dem = 0;
  control::PowerDownRegulator::Outputs cmd;
  plant::TurbineOutputs y;
};

// Closed loop of a fresh regulator on the plant, started at `start` (the regulator initialised
// there), with the demanded power p_dem(t) and wind(t).
std::vector<Record> run(const Dtu& d, const plant::SteadyState& start, const core::SignalPtr& wind,
                        const std::function<double(double)>& p_dem, double duration_s) {
  plant::FarmPlant plant({d.dynamics}, {wind});
  plant.reset(0.0, {start.x.begin(), start.x.end()});
  control::PowerDownRegulator reg(d.cfg, d.turbine, kDt);
  reg.initialise(start.outputs.generator_speed_rad_s, start.inputs.pitch_command_rad,
                 start.inputs.torque_command_n_m);
  std::vector<Record> out;
  const long steps = std::lround(duration_s / kDt);
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * kDt;
    Record r;
    r.t = t;
    r.p_dem = p_dem(t);
    r.y = plant.outputs(0);
    r.cmd = reg.step({r.y.generator_speed_rad_s, r.p_dem});
    plant.set_commands(0, r.cmd.pitch_command_rad, r.cmd.torque_command_n_m);
    out.push_back(r);
    if (k < steps) plant.advance_to(static_cast<double>(k + 1) * kDt);
  }
  EXPECT_EQ(reg.state().rejected_inputs, 0);
  return out;
}
}  // namespace

TEST(PowerDownRegulator, TrimmedThrustFallsStrictlyWithDemandedPower) {
  const Dtu d;
  const double v = 9.0;
  const auto greedy = d.trim(v, kInf);
  EXPECT_GT(greedy.outputs.electrical_power_w, 5.0e6);  // 5 MW is a down-regulation at 9 m/s
  double last_thrust = greedy.outputs.aero.thrust_n;
  int points = 0;
  for (double p = 5.0e6; p >= 2.0e6 - 1.0; p -= 0.5e6) {
    const auto st = d.trim(v, p);
    EXPECT_TRUE(st.pitching) << p;  // pitch loop active: the APC set-point holds the speed
    EXPECT_NEAR(st.outputs.electrical_power_w / p, 1.0, 1e-3) << p;
    EXPECT_NEAR(st.outputs.generator_speed_rad_s, d.regulator.speed_reference_rad_s(p), 1e-6);
    EXPECT_LT(st.outputs.aero.thrust_n, last_thrust) << p;
    EXPECT_GT(st.outputs.pitch_rad, d.cfg.pitch.fine_pitch_rad) << p;
    last_thrust = st.outputs.aero.thrust_n;
    ++points;
  }
  EXPECT_EQ(points, 7);
  // The whole range takes a sizeable share of the thrust off (paper: 512 kN at 4 MW, vs ~1 MN).
  EXPECT_LT(last_thrust, 0.6 * greedy.outputs.aero.thrust_n);
}

class PowerDownSettle : public ::testing::TestWithParam<double> {};

TEST_P(PowerDownSettle, ClosedLoopSettlesOnTheTrim) {
  const Dtu d;
  const double v = 9.0, p = GetParam();
  const auto expected = d.trim(v, p);
  // Start greedy (the baseline's steady state) and demand p from t = 0.
  const auto s = run(
      d, d.trim(v, kInf), core::make_constant(v), [p](double) { return p; }, 300.0);
  const auto& end = s.back();
  EXPECT_FALSE(end.cmd.greedy);
  EXPECT_NEAR(end.y.electrical_power_w / p, 1.0, 0.01);
  EXPECT_NEAR(end.y.aero.thrust_n / expected.outputs.aero.thrust_n, 1.0, 0.01);
  EXPECT_NEAR(end.y.generator_speed_rad_s / expected.outputs.generator_speed_rad_s, 1.0, 0.01);
  EXPECT_NEAR(end.y.pitch_rad, expected.outputs.pitch_rad, 0.2 * std::numbers::pi / 180);
  // Settled: the last 50 s sit within 1 % of P_dem.
  for (const auto& r : s) {
    if (r.t >= 250.0) {
      ASSERT_NEAR(r.y.electrical_power_w / p, 1.0, 0.01) << r.t;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(PowerDownPdem, PowerDownSettle, ::testing::Values(4.0e6, 2.5e6));

TEST(PowerDownRegulator, SpeedReferenceInvertsTheLawPower) {
  const Dtu d;
  const auto& reg = d.regulator;
  const double w0 = d.cfg.torque.cut_in_generator_speed_rad_s;
  const double w1 = reg.torque_law().region3_speed_rad_s();
  // Up to (not at) the start of region 3, where P reaches rated and the reference clamps.
  for (int i = 1; i < 500; ++i) {
    const double w = w0 + (w1 - w0) * i / 500.0;
    const double p = reg.law_power_w(w);
    ASSERT_GT(p, 0.0);
    ASSERT_NEAR(reg.speed_reference_rad_s(p), w, 1e-3) << w;
  }
  for (int i = 1; i < 1000; ++i) {
    const double p = d.turbine.generator.rated_power_w * i / 1000.0;
    ASSERT_NEAR(reg.law_power_w(reg.speed_reference_rad_s(p)) / p, 1.0, 1e-3) << p;
  }
}

TEST(PowerDownRegulator, SpeedReferenceIsMonotoneAndClampsAtRated) {
  const Dtu d;
  const auto& reg = d.regulator;
  const double rated = d.turbine.generator.rated_power_w;
  const double setpoint = d.cfg.pitch.setpoint_generator_speed_rad_s;
  double last = reg.speed_reference_rad_s(0.0);
  EXPECT_GE(last, d.cfg.torque.cut_in_generator_speed_rad_s - 1e-9);
  for (int i = 1; i < 2000; ++i) {
    const double w = reg.speed_reference_rad_s(rated * i / 2000.0);
    ASSERT_GT(w, last) << i;
    ASSERT_LE(w, setpoint) << i;
    last = w;
  }
  EXPECT_NEAR(last, reg.torque_law().region3_speed_rad_s(), 0.05);
  for (double p : {rated, 1.0001 * rated, 2.0 * rated, kInf}) {
    EXPECT_EQ(reg.speed_reference_rad_s(p), setpoint) << p;
  }
}

TEST(PowerDownRegulator, InfiniteOrAboveRatedDemandIsTheBaselineBitForBit) {
  const Dtu d;
  // A closed-loop baseline run through regions 2, 2.5 and 3 (8 -> 13 -> 9 m/s).
  const auto wind = core::make_ramps({0, 40, 120, 200, 260}, {8.0, 8.0, 13.0, 13.0, 9.0});
  control::BaselineController base(d.cfg, d.turbine, kDt);
  const auto st = plant::trim(d.dynamics, sim::baseline_operating_law(base), 8.0);
  plant::FarmPlant plant({d.dynamics}, {wind});
  plant.reset(0.0, {st.x.begin(), st.x.end()});
  const double rated = d.turbine.generator.rated_power_w;
  std::vector<double> demands = {kInf, rated, 2.0 * rated};
  std::vector<control::PowerDownRegulator> regs;
  regs.reserve(demands.size());
  for (std::size_t i = 0; i < demands.size(); ++i) regs.emplace_back(d.cfg, d.turbine, kDt);
  base.initialise(st.outputs.generator_speed_rad_s, st.inputs.pitch_command_rad,
                  st.inputs.torque_command_n_m);
  for (auto& r : regs) {
    r.initialise(st.outputs.generator_speed_rad_s, st.inputs.pitch_command_rad,
                 st.inputs.torque_command_n_m);
  }
  bool saw_region3 = false, saw_region2 = false;
  for (long k = 0; k <= 6000; ++k) {
    const double speed = plant.outputs(0).generator_speed_rad_s;
    const auto b = base.step({speed});
    for (std::size_t i = 0; i < regs.size(); ++i) {
      const auto r = regs[i].step({speed, demands[i]});
      ASSERT_EQ(r.pitch_command_rad, b.pitch_command_rad) << demands[i] << " step " << k;
      ASSERT_EQ(r.torque_command_n_m, b.torque_command_n_m) << demands[i] << " step " << k;
      ASSERT_EQ(r.filtered_generator_speed_rad_s, b.filtered_generator_speed_rad_s);
      ASSERT_EQ(r.speed_reference_rad_s, b.speed_reference_rad_s);
      ASSERT_TRUE(r.greedy);
      ASSERT_EQ(r.region, b.region);
    }
    saw_region3 = saw_region3 || b.region == 3.0;
    saw_region2 = saw_region2 || b.region == 2.0;
    plant.set_commands(0, b.pitch_command_rad, b.torque_command_n_m);
    if (k < 6000) plant.advance_to(static_cast<double>(k + 1) * kDt);
  }
  EXPECT_TRUE(saw_region2);
  EXPECT_TRUE(saw_region3);
}

TEST(PowerDownRegulator, DemandAboveWhatTheWindGivesIsGreedy) {
  // Below rated wind a P_dem under rated but above the available power changes nothing either.
  const Dtu d;
  const auto wind = core::make_ramps({0, 60, 120}, {7.0, 10.0, 8.0});
  const auto base_run = [&](double p) {
    return run(
        d, d.trim(7.0, kInf), wind, [p](double) { return p; }, 150.0);
  };
  const auto b = base_run(kInf);
  const auto r = base_run(9.0e6);
  ASSERT_EQ(b.size(), r.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    ASSERT_TRUE(r[i].cmd.greedy) << r[i].t;
    ASSERT_EQ(r[i].cmd.pitch_command_rad, b[i].cmd.pitch_command_rad) << r[i].t;
    ASSERT_EQ(r[i].cmd.torque_command_n_m, b[i].cmd.torque_command_n_m) << r[i].t;
  }
}

TEST(PowerDownRegulator, SwitchingToGreedyAndBackIsBumpless) {
  const Dtu d;
  const double v = 9.0, p_low = 4.0e6;
  const double t_up = 60.0, t_down = 180.0;
  const auto p_dem = [&](double t) { return (t >= t_up && t < t_down) ? kInf : p_low; };
  const auto s = run(d, d.trim(v, p_low), core::make_constant(v), p_dem, 360.0);
  const double max_pitch_step = d.cfg.pitch.max_rate_rad_s * kDt;
  const double max_torque_step = d.turbine.generator.max_torque_rate_n_m_s * kDt;
  double largest_pitch_step = 0;
  for (std::size_t i = 1; i < s.size(); ++i) {
    const double dp = std::abs(s[i].cmd.pitch_command_rad - s[i - 1].cmd.pitch_command_rad);
    const double dq = std::abs(s[i].cmd.torque_command_n_m - s[i - 1].cmd.torque_command_n_m);
    ASSERT_LE(dp, max_pitch_step * (1 + 1e-12)) << s[i].t;
    ASSERT_LE(dq, max_torque_step * (1 + 1e-12)) << s[i].t;
    largest_pitch_step = std::max(largest_pitch_step, dp);
  }
  EXPECT_GT(largest_pitch_step, 0.1 * max_pitch_step);  // the pitch did move
  const auto at = [&](double t) { return s[static_cast<std::size_t>(std::lround(t / kDt))]; };
  // Down-regulated at the start (no start-up transient), greedy in between, down again after.
  EXPECT_FALSE(at(t_up - kDt).cmd.greedy);
  EXPECT_NEAR(at(t_up - kDt).y.electrical_power_w / p_low, 1.0, 1e-3);
  EXPECT_TRUE(at(t_up).cmd.greedy);
  EXPECT_TRUE(at(t_down - kDt).cmd.greedy);
  const double greedy_power = d.trim(v, kInf).outputs.electrical_power_w;
  EXPECT_NEAR(at(t_down - kDt).y.electrical_power_w / greedy_power, 1.0, 0.01);
  EXPECT_FALSE(at(t_down + 1.0).cmd.greedy);
  EXPECT_NEAR(s.back().y.electrical_power_w / p_low, 1.0, 0.01);
  // Entering the tracking mode from greedy starts the speed reference at the measured speed:
  // no proportional kick of the pitch at the switch.
  const auto before = at(t_down - kDt), after = at(t_down);
  EXPECT_LT(std::abs(after.cmd.pitch_command_rad - before.cmd.pitch_command_rad),
            0.25 * max_pitch_step);
}

TEST(PowerDownRegulator, ReleaseToGreedyBelowRatedDoesNotSpikeTorqueOrPower) {
  // Releasing a 4 MW down-regulation at 9 m/s (P_dem -> +inf) should bring the turbine back to
  // its greedy point (5.25 MW) without asking the generator for more than the wind gives. The
  // pitch is then still well above fine + switch, so "pitching" must not put the torque law in
  // region 3 (rated-power torque) at a below-rated wind.
  const Dtu d;
  const double v = 9.0, p_low = 4.0e6, t_up = 60.0;
  const auto s = run(
      d, d.trim(v, p_low), core::make_constant(v),
      [&](double t) { return t >= t_up ? kInf : p_low; }, 120.0);
  const double greedy_power = d.trim(v, kInf).outputs.electrical_power_w;
  double peak_power = 0, peak_torque_jump = 0;
  for (std::size_t i = 1; i < s.size(); ++i) {
    peak_power = std::max(peak_power, s[i].y.electrical_power_w);
    peak_torque_jump = std::max(
        peak_torque_jump, std::abs(s[i].cmd.torque_command_n_m - s[i - 1].cmd.torque_command_n_m));
  }
  EXPECT_LT(peak_power, 1.1 * greedy_power);
  // A bumpless transfer does not double the torque command in one step.
  EXPECT_LT(peak_torque_jump, 0.25 * s.front().cmd.torque_command_n_m);
}
