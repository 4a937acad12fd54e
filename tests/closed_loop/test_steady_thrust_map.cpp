// The feed-forward's steady thrust map against the plant's own trim under the same
// down-regulator (independent code: the plant's root solver and its full turbine model).
#include <gtest/gtest.h>

#include <cmath>

#include "farmsim/lib/simulation.h"
#include "paths.h"
#include "plant/trim/steady_state.h"
#include "turbine_agent/control/turbine_controller.h"

using namespace farm;

namespace {
struct Dtu {
  core::TurbineConfig turbine = core::load_turbine_config(test::config("turbines/dtu10mw.yaml"));
  control::ControllerConfig cfg =
      control::load_controller_config(test::config("controllers/dtu10mw.yaml"), turbine);
  control::TurbineController c{cfg, turbine, 0.05};
  plant::TurbineDynamics dyn{turbine};
  double trimmed_thrust(double v, double p) const {
    return plant::trim(dyn, sim::operating_law(c.regulator(), p), v).outputs.aero.thrust_n;
  }
};
}  // namespace

class SteadyThrustMapAt : public ::testing::TestWithParam<double> {};

TEST_P(SteadyThrustMapAt, MatchesThePlantsTrimAndInvertsIt) {
  const Dtu d;
  const double v = GetParam();
  const auto& map = *d.c.thrust_map();
  const double p_av = d.c.available_power_w(v);
  for (double f : {0.3, 0.5, 0.7, 0.9}) {
    const double p = f * p_av;
    const double trim = d.trimmed_thrust(v, p);
    EXPECT_NEAR(map.thrust_n(v, p) / trim, 1.0, 0.01) << v << " m/s, " << p / 1e6 << " MW";
    EXPECT_NEAR(map.inverse_power_w(trim, v) / p, 1.0, 0.02) << v << " m/s, " << p / 1e6 << " MW";
  }
  // A limit above the greedy thrust cannot bind: no feed-forward.
  EXPECT_TRUE(std::isinf(map.inverse_power_w(1.05 * d.trimmed_thrust(v, 2.0e7), v)));
}

INSTANTIATE_TEST_SUITE_P(Winds, SteadyThrustMapAt, ::testing::Values(7.0, 9.0, 11.0, 13.0));

// From the down-regulation floor up (below it, at high wind and pitch, thrust need not fall with
// power: the inverse searches from the top for that reason).
TEST(SteadyThrustMap, ThrustRisesWithDemandedPowerAtAFixedWind) {
  const Dtu d;
  const auto& map = *d.c.thrust_map();
  for (double v : {8.0, 10.0, 12.0}) {
    double last = 0;
    for (double p = d.cfg.thrust.min_demanded_power_w; p < d.c.available_power_w(v); p += 0.25e6) {
      const double f = map.thrust_n(v, p);
      EXPECT_GT(f, last) << v << " m/s " << p;
      last = f;
    }
  }
}
