// Benchmarks of the empirical Gaussian model and the cubature grid, side by side with FLORIS.
//   build/bench/farm_bench --benchmark_filter=WakeModels
// Steady: bench/data/emgauss_cubature4_10x10.yaml (a FLORIS input: 100 NREL 5 MW, empirical
// Gaussian with wake-induced mixing on a 4-point cubature grid, 8 m/s, TI 6 %) over 100
// directions, through the same steady evaluation as `farmsim steady` (rotor winds and powers).
// BM_WakeModelsFlorisSteady runs FLORIS on the same file in the same run
// (bench/floris_steady_throughput.py; FLORIS from the Python path, e.g. PYTHONPATH=<a FLORIS
// source tree>); without FLORIS it reports an error and the others still run.
// Dynamic: the in-process farm plant with 100 DTU 10 MW at 5 D under each wake set-up.
#include <benchmark/benchmark.h>

#include <sys/wait.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "core/farm/farm_config.h"
#include "farmsim/lib/farm_simulation.h"
#include "farmsim/lib/steady_farm.h"

using namespace farm;

namespace {

namespace fs = std::filesystem;

constexpr int kDirections = 100;

fs::path source(const std::string& rel) {
  return fs::path(FARM_SOURCE_DIR) / rel;
}

std::vector<double> directions() {
  std::vector<double> d;
  for (int k = 0; k < kDirections; ++k) d.push_back(k * (360.0 / kDirections));
  return d;
}

// 100 directions x 100 turbines per iteration: 10^4 turbine-evaluations.
void steady_file(benchmark::State& state, const std::string& velocity_model,
                 const std::string& grid, int points) {
  core::FarmConfig farm = core::load_farm_config(source("bench/data/emgauss_cubature4_10x10.yaml"));
  if (!velocity_model.empty()) {
    farm.wake.velocity_model = velocity_model;
    farm.wake.turbulence_model =
        velocity_model == "empirical_gauss" ? "wake_induced_mixing" : "crespo_hernandez";
    farm.wake.rotor_grid = grid;
    farm.wake.rotor_points = points;
  }
  const auto dirs = directions();
  double sink = 0;
  for (auto _ : state) {
    const auto rows = sim::evaluate_steady_farm(farm, {8.0}, dirs, 0.06, "");
    sink += rows.back().power_kW;
    benchmark::DoNotOptimize(sink);
  }
  state.counters["turbine_evaluations_per_s"] =
      benchmark::Counter(static_cast<double>(kDirections * farm.turbines.size()),
                         benchmark::Counter::kIsIterationInvariantRate);
}

// FLORIS's best of 3 on the same file, as manual time.
void floris_steady(benchmark::State& state) {
  const std::string cmd = "/usr/bin/python3 '" +
                          source("bench/floris_steady_throughput.py").string() + "' '" +
                          source("bench/data/emgauss_cubature4_10x10.yaml").string() + "' " +
                          std::to_string(kDirections) + " 3";
  for (auto _ : state) {
    std::FILE* p = ::popen(cmd.c_str(), "r");
    double seconds = -1;
    if (p) {
      if (std::fscanf(p, "%lf", &seconds) != 1) seconds = -1;
      const int status = ::pclose(p);
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) seconds = -1;
    }
    if (!(seconds > 0)) {
      state.SkipWithError(
          "FLORIS not importable by /usr/bin/python3: put a FLORIS source tree on PYTHONPATH "
          "(bench/README.md)");
      break;
    }
    state.SetIterationTime(seconds);
  }
  state.counters["turbine_evaluations_per_s"] =
      benchmark::Counter(kDirections * 100.0, benchmark::Counter::kIsIterationInvariantRate);
}

// The in-process farm plant: N DTU 10 MW in a near-square grid at 5 D, 9 m/s from 270 deg,
// greedy, 0.05 s control step, 1 s wake step, 60 s simulated (the set-up of BM_FarmRealTime).
sim::FarmScenario dynamic_scenario(int n, const core::WakeSettings& wake) {
  auto type = std::make_shared<core::FarmTurbineType>();
  type->name = "dtu10mw";
  type->dynamics = std::make_shared<core::TurbineConfig>(
      core::load_turbine_config(source("configs/turbines/dtu10mw.yaml")));
  type->rotor_diameter_m = 2 * type->dynamics->rotor.radius_m;
  type->hub_height_m = type->dynamics->rotor.hub_height_m;
  const auto controller =
      control::load_controller_config(source("configs/controllers/dtu10mw.yaml"), *type->dynamics);
  sim::FarmScenario s;
  s.name = "bench_wake_models";
  const int columns = static_cast<int>(std::ceil(std::sqrt(n)));
  for (int i = 0; i < n; ++i) {
    s.farm.turbines.push_back({i + 1, 5 * type->rotor_diameter_m * (i % columns),
                               5 * type->rotor_diameter_m * (i / columns), type});
    s.controllers.push_back(controller);
    s.references.push_back({core::make_constant(10e6), nullptr, 0.0});
  }
  s.farm.wake = wake;
  s.farm.ambient.wind_speed_m_s = 9.0;
  s.farm.ambient.direction_deg = 270.0;
  s.duration_s = 60.0;
  s.control_step_s = 0.05;
  s.steps = std::lround(s.duration_s / s.control_step_s);
  s.output_every = 20;
  s.wake_every = 20;
  s.wind_speed_m_s = core::make_constant(9.0);
  s.wind_direction_deg = core::make_constant(270.0);
  s.turbulence_intensity = 0.06;
  return s;
}

void dynamic_farm(benchmark::State& state, const std::string& velocity_model,
                  const std::string& grid, int points) {
  core::WakeSettings w;
  w.velocity_model = velocity_model;
  w.turbulence_model =
      velocity_model == "empirical_gauss" ? "wake_induced_mixing" : "crespo_hernandez";
  w.rotor_grid = grid;
  w.rotor_points = points;
  const int n = static_cast<int>(state.range(0));
  const sim::FarmScenario s = dynamic_scenario(n, w);
  for (auto _ : state) benchmark::DoNotOptimize(sim::run_farm_scenario(s));
  state.counters["real_time_factor"] = benchmark::Counter(
      s.duration_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

static void BM_WakeModelsSteadyEmpiricalCubature4(benchmark::State& state) {
  steady_file(state, "", "", 0);  // the file as it is
}
BENCHMARK(BM_WakeModelsSteadyEmpiricalCubature4)->Unit(benchmark::kMillisecond);

static void BM_WakeModelsSteadyGaussGrid3(benchmark::State& state) {
  steady_file(state, "gauss", "turbine_grid", 3);
}
BENCHMARK(BM_WakeModelsSteadyGaussGrid3)->Unit(benchmark::kMillisecond);

static void BM_WakeModelsFlorisSteadyEmpiricalCubature4(benchmark::State& state) {
  floris_steady(state);
}
BENCHMARK(BM_WakeModelsFlorisSteadyEmpiricalCubature4)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->Iterations(1);

static void BM_WakeModelsDynamicEmpiricalCubature4(benchmark::State& state) {
  dynamic_farm(state, "empirical_gauss", "turbine_cubature_grid", 4);
}
BENCHMARK(BM_WakeModelsDynamicEmpiricalCubature4)
    ->Arg(100)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

static void BM_WakeModelsDynamicGaussGrid3(benchmark::State& state) {
  dynamic_farm(state, "gauss", "turbine_grid", 3);
}
BENCHMARK(BM_WakeModelsDynamicGaussGrid3)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(1);
