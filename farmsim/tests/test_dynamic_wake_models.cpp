// The dynamic farm plant with the empirical Gaussian on a cubature grid: a derating upstream
// reaches the turbine behind after the advection delay, and the steady start is FLORIS-like.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "farmsim/lib/farm_simulation.h"
#include "farmsim/lib/steady_farm.h"

namespace farm {
namespace {

namespace fs = std::filesystem;

fs::path source(const std::string& rel) {
  return fs::path(FARM_SOURCE_DIR) / rel;
}

double mean_over(const sim::TimeSeries& ts, const std::string& column, double t0, double t1) {
  const auto& t = ts.column("Time_s");
  const auto& v = ts.column(column);
  double s = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= t0 && t[i] <= t1) s += v[i], ++n;
  }
  return s / n;
}

// Two DTU 10 MW at 7 D, 9 m/s from the west; turbine 1 derated from 10 MW to 5 MW at t = 20 s.
sim::FarmScenario two_turbines(const core::WakeSettings& wake) {
  auto type = std::make_shared<core::FarmTurbineType>();
  type->name = "dtu10mw";
  type->dynamics = std::make_shared<core::TurbineConfig>(
      core::load_turbine_config(source("configs/turbines/dtu10mw.yaml")));
  type->rotor_diameter_m = 2 * type->dynamics->rotor.radius_m;
  type->hub_height_m = type->dynamics->rotor.hub_height_m;
  const auto controller =
      control::load_controller_config(source("configs/controllers/dtu10mw.yaml"), *type->dynamics);
  sim::FarmScenario s;
  s.name = "two_turbines";
  for (int i = 0; i < 2; ++i) {
    s.farm.turbines.push_back({i + 1, 7 * type->rotor_diameter_m * i, 0.0, type});
    s.controllers.push_back(controller);
    s.controller_turbines.push_back(*type->dynamics);
  }
  s.references.push_back({core::make_steps(10e6, {20.0}, {5e6}), nullptr, 0.0});
  s.references.push_back({core::make_constant(10e6), nullptr, 0.0});
  s.farm.wake = wake;
  s.farm.ambient.wind_speed_m_s = 9.0;
  s.farm.ambient.direction_deg = 270.0;
  s.duration_s = 260.0;
  s.control_step_s = 0.05;
  s.steps = std::lround(s.duration_s / s.control_step_s);
  s.output_every = 20;
  s.wake_every = 20;
  s.wind_speed_m_s = core::make_constant(9.0);
  s.wind_direction_deg = core::make_constant(270.0);
  s.turbulence_intensity = 0.06;
  return s;
}

TEST(DynamicWakeModels, EmpiricalGaussOnCubatureCarriesADerateDownstreamAfterTheDelay) {
  core::WakeSettings w;
  w.velocity_model = "empirical_gauss";
  w.turbulence_model = "wake_induced_mixing";
  w.rotor_grid = "turbine_cubature_grid";
  w.rotor_points = 4;
  const auto s = two_turbines(w);
  const auto r = sim::run_farm_scenario(s, sim::SeriesOutput::in_memory());
  // 7 D = 1248 m at 9 m/s: about 139 s from turbine 1 to turbine 2.
  const double before = mean_over(r.turbines[1], "Wind_m_s", 10, 19);
  const double still = mean_over(r.turbines[1], "Wind_m_s", 100, 140);
  const double after = mean_over(r.turbines[1], "Wind_m_s", 230, 260);
  EXPECT_LT(before, 0.9 * 9.0);  // waked
  EXPECT_NEAR(still, before, 1e-9 * before);
  EXPECT_GT(after, before * 1.02);

  // The steady start is the steady model's (same grid and model) within the trim's accuracy.
  core::FarmConfig f = s.farm;
  const auto steady =
      sim::evaluate_steady_farm(f, {9.0}, {270.0}, 0.06, "", source("configs/controllers"));
  EXPECT_NEAR(before, steady[1].wind_m_s, 0.01 * steady[1].wind_m_s);
}

}  // namespace
}  // namespace farm
