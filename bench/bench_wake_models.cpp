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

#include "bench/grid_scenario.h"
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

// The in-process farm plant of BM_FarmRealTime (bench/grid_scenario.h), 60 s, with this wake
// model and rotor grid.
sim::FarmScenario dynamic_scenario(int n, const core::WakeSettings& wake) {
  sim::FarmScenario s = bench::grid_scenario(n, 60.0);
  s.name = "bench_wake_models";
  s.farm.wake = wake;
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
  for (auto _ : state)
    benchmark::DoNotOptimize(sim::run_farm_scenario(s, sim::SeriesOutput::in_memory()));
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
