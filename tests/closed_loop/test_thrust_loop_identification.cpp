// The identified thrust loop of the DTU 10 MW (regression pins), and the margins of the shipped
// design measured on it at every point of the grid; the paper's gain on the same loop.
#include <gtest/gtest.h>

#include <cmath>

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
  EXPECT_NEAR(r.step_overshoot, 0.93, 0.05);
  EXPECT_LT(r.first_order.r_squared, 0.4);
  EXPECT_GT(r.second_order.r_squared, 0.94);
  // The chirp and the linearisation agree over the swept band.
  EXPECT_LT(r.chirp_difference, 0.25);
}

TEST(ThrustLoopIdentification, ShippedDesignKeepsTheMarginsAtEveryPoint) {
  const Dtu d;
  const control::TurbineController c(d.cfg, d.turbine, 0.05);
  const sim::LoopIdentificationSetup setup;
  for (const auto& p : sim::loop_operating_grid(d.turbine, d.cfg, 6.0, 13.0, 4)) {
    const auto r = sim::identify_loop(d.turbine, d.cfg, p, setup, false);
    const auto [kp, ki] = c.thrust_gains(r.wind_estimate_m_s);
    const auto m = sim::thrust_loop_margins(d.turbine, d.cfg, r, kp, ki, setup.dt_s);
    EXPECT_GE(m.gain_margin_db, 6.0) << p.wind_m_s << " m/s, " << p.demanded_power_w / 1e6 << " MW";
    EXPECT_GE(m.phase_margin_deg, 45.0)
        << p.wind_m_s << " m/s, " << p.demanded_power_w / 1e6 << " MW";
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
