// The identified thrust loop of the DTU 10 MW (regression pins); the margins of every shipped
// turbine's schedule at every point of its grid; the schedule's design; the paper's gain on the
// same loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "farmsim/lib/loop_identification.h"
#include "paths.h"
#include "turbine_agent/control/thrust_loop_design.h"
#include "turbine_agent/control/turbine_controller.h"

using namespace farm;

namespace {
struct Dtu {
  core::TurbineConfig turbine = core::load_turbine_config(test::config("turbines/dtu10mw.yaml"));
  control::ControllerConfig cfg =
      control::load_controller_config(test::config("controllers/dtu10mw.yaml"), turbine);
};
const sim::LoopResponse& nine_at_three() {
  static const Dtu d;
  static const auto r = sim::identify_loop(d.turbine, d.cfg, {9.0, 3.0e6}, {}, true);
  return r;
}
}  // namespace

TEST(ThrustLoopIdentification, DtuAtNineMetresPerSecondThreeMegawatts) {
  const auto& r = nine_at_three();
  EXPECT_NEAR(r.thrust_estimate_n, 418.9e3, 2e3);
  EXPECT_NEAR(r.second_order.gain * 1e3, 156.1, 2.0);  // N/W -> kN/MW
  // The response undershoots its new value by most of the step (a lead in the loop): a first
  // order explains little of it, a second order with a zero nearly all.
  EXPECT_NEAR(r.step_overshoot, 0.84, 0.05);
  EXPECT_LT(r.first_order.r_squared, 0.4);
  EXPECT_GT(r.second_order.r_squared, 0.94);
  // The chirp and the linearisation agree over the swept band.
  EXPECT_LT(r.chirp_difference, 0.25);
}

// Every shipped turbine's schedule keeps GM >= 6 dB and PM >= 45 deg at every point of the
// grid it was designed on (winds 6 to 13 m/s, `levels` powers from the floor to 95 % of the
// available power), with the gains the controller schedules at the point's wind estimate.
struct ShippedTurbine {
  const char* name;
  int levels;
};
class ShippedDesign : public ::testing::TestWithParam<ShippedTurbine> {};

TEST_P(ShippedDesign, KeepsTheMarginsAtEveryPoint) {
  const std::string name = GetParam().name;
  const auto turbine = core::load_turbine_config(test::config("turbines/" + name + ".yaml"));
  const auto cfg =
      control::load_controller_config(test::config("controllers/" + name + ".yaml"), turbine);
  const control::TurbineController c(cfg, turbine, 0.05);
  const sim::LoopIdentificationSetup setup;
  const auto grid = sim::loop_operating_grid(turbine, cfg, 6.0, 13.0, GetParam().levels);
  EXPECT_GE(grid.size(), 8u * GetParam().levels - GetParam().levels);
  for (const auto& p : grid) {
    const auto r = sim::identify_loop(turbine, cfg, p, setup, false);
    const auto [kp, ki] = c.thrust_gains(r.wind_estimate_m_s);
    const auto m = sim::thrust_loop_margins(turbine, cfg, r, kp, ki, setup.dt_s);
    EXPECT_GE(m.gain_margin_db, 6.0) << p.wind_m_s << " m/s, " << p.demanded_power_w / 1e6 << " MW";
    EXPECT_GE(m.phase_margin_deg, 45.0)
        << p.wind_m_s << " m/s, " << p.demanded_power_w / 1e6 << " MW";
  }
}

INSTANTIATE_TEST_SUITE_P(ThrustLoopIdentification, ShippedDesign,
                         ::testing::Values(ShippedTurbine{"dtu10mw", 4},
                                           ShippedTurbine{"nrel5mw", 3},
                                           ShippedTurbine{"iea15mw", 3}),
                         [](const auto& info) { return std::string(info.param.name); });

// The design on identified responses: at 13 m/s on the NREL 5 MW the designed gains hold the
// targets plus the allowance at every power; asking for more than any PI of the grid gives is
// an error naming the wind.
TEST(ThrustLoopIdentification, DesignHoldsTheTargetsOrSaysWhereItCannot) {
  const auto turbine = core::load_turbine_config(test::config("turbines/nrel5mw.yaml"));
  const auto cfg =
      control::load_controller_config(test::config("controllers/nrel5mw.yaml"), turbine);
  const sim::LoopIdentificationSetup setup;
  std::vector<sim::LoopResponse> rs;
  for (const auto& p : sim::loop_operating_grid(turbine, cfg, 13.0, 13.0, 3)) {
    rs.push_back(sim::identify_loop(turbine, cfg, p, setup, false));
  }
  ASSERT_EQ(rs.size(), 3u);
  const sim::ThrustGainDesignTargets t;
  const auto d = sim::design_thrust_schedule(turbine, cfg, rs, setup.dt_s, t);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].wind_m_s, 13.0);
  EXPECT_GE(d[0].worst.gain_margin_db, t.gm_min_db + t.allowance_db);
  EXPECT_GE(d[0].worst.phase_margin_deg, t.pm_min_deg + t.allowance_deg);
  EXPECT_GT(d[0].worst.crossover_rad_s, 0.0);
  // No crossover above the placed pitch loop's natural frequency (0.33 rad/s: ROSCO's 0.6 rad/s
  // lowered to keep 30 deg with the speed filter).
  const double wn =
      control::PowerDownRegulator(cfg, turbine, setup.dt_s).placed_pitch_natural_frequency_rad_s();
  EXPECT_NEAR(wn, 0.33, 0.01);
  EXPECT_LE(d[0].worst.crossover_rad_s, wn);
  for (const auto& r : rs) {
    const auto m =
        sim::thrust_loop_margins(turbine, cfg, r, d[0].kp_w_per_n, d[0].ki_w_per_n_s, setup.dt_s);
    EXPECT_GE(m.gain_margin_db, t.gm_min_db + t.allowance_db);
  }
  sim::ThrustGainDesignTargets impossible;
  impossible.allowance_db = 40.0;  // GM >= 46 dB with K_I >= 1 W/(N s): 20 times the old K_I
  impossible.ki_from_w_per_n_s = 1.0;
  try {
    sim::design_thrust_schedule(turbine, cfg, rs, setup.dt_s, impossible);
    ADD_FAILURE() << "expected no design";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("13.0"), std::string::npos) << e.what();
  }
}

TEST(ThrustLoopIdentification, ThePapersGainIsUnstableOnThisLoop) {
  const Dtu d;
  control::ControllerConfig paper = d.cfg;
  paper.thrust.model = "paper";
  paper.thrust.feedforward = false;
  const auto k = control::design_thrust_loop(d.cfg.thrust.paper, d.cfg.thrust.damping_ratio);
  const auto r = sim::identify_loop(d.turbine, paper, {9.0, 3.0e6}, {}, false);
  const auto m = sim::thrust_loop_margins(d.turbine, paper, r, k.kp_w_per_n, k.ki_w_per_n_s, 0.05);
  EXPECT_LT(m.gain_margin_db, 0.0);
}
