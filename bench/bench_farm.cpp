// Farm plant in-process: step cost and real-time factor against the number of turbines.
#include <benchmark/benchmark.h>

#include <cmath>

#include "bench/grid_scenario.h"
#include "farmsim/lib/farm_simulation.h"

using namespace farm;

namespace {
std::filesystem::path config(const std::string& rel) {
  return std::filesystem::path(FARM_SOURCE_DIR) / "configs" / rel;
}

}  // namespace

sim::FarmScenario bench::grid_scenario(int n, double duration_s) {
  auto type = std::make_shared<core::FarmTurbineType>();
  type->name = "dtu10mw";
  type->dynamics = std::make_shared<core::TurbineConfig>(
      core::load_turbine_config(config("turbines/dtu10mw.yaml")));
  type->rotor_diameter_m = 2 * type->dynamics->rotor.radius_m;
  type->hub_height_m = type->dynamics->rotor.hub_height_m;
  const auto controller =
      control::load_controller_config(config("controllers/dtu10mw.yaml"), *type->dynamics);
  sim::FarmScenario s;
  s.name = "bench_grid";
  const int columns = static_cast<int>(std::ceil(std::sqrt(n)));
  for (int i = 0; i < n; ++i) {
    s.farm.turbines.push_back({i + 1, 5 * type->rotor_diameter_m * (i % columns),
                               5 * type->rotor_diameter_m * (i / columns), type});
    s.controllers.push_back(controller);
    s.controller_turbines.push_back(*type->dynamics);
    s.references.push_back({core::make_constant(10e6), nullptr, 0.0});
  }
  s.farm.ambient.wind_speed_m_s = 9.0;
  s.farm.ambient.direction_deg = 270.0;
  s.duration_s = duration_s;
  s.control_step_s = 0.05;
  s.steps = std::lround(duration_s / s.control_step_s);
  s.output_every = 20;
  s.wake_every = 20;
  s.wind_speed_m_s = core::make_constant(9.0);
  s.wind_direction_deg = core::make_constant(270.0);
  s.turbulence_intensity = 0.06;
  return s;
}

static void BM_FarmRealTime(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const sim::FarmScenario s = bench::grid_scenario(n, 60.0);
  for (auto _ : state)
    benchmark::DoNotOptimize(sim::run_farm_scenario(s, sim::SeriesOutput::in_memory()));
  state.counters["turbines"] = n;
  state.counters["real_time_factor"] = benchmark::Counter(
      s.duration_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["us_per_turbine_step"] =
      benchmark::Counter(static_cast<double>(s.steps) * n * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_FarmRealTime)
    ->Arg(1)
    ->Arg(10)
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
