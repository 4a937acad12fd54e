// Benchmarks of the single-turbine building blocks and the in-process real-time factor.
//   build/bench/farm_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <cmath>

#include "farmsim/lib/simulation.h"
#include "plant/farm_plant.h"

using namespace farm;

namespace {
std::filesystem::path config(const std::string& rel) {
  return std::filesystem::path(FARM_SOURCE_DIR) / "configs" / rel;
}

struct Dtu {
  core::TurbineConfig turbine = core::load_turbine_config(config("turbines/dtu10mw.yaml"));
  control::ControllerConfig controller =
      control::load_controller_config(config("controllers/dtu10mw.yaml"), turbine);
};
}  // namespace

// One step of the baseline controller (filter, torque law, gain-scheduled PI, rate limits).
static void BM_BaselineControllerStep(benchmark::State& state) {
  Dtu d;
  control::BaselineController c(d.controller, d.turbine, 0.05);
  c.initialise(50.265, 0.1, 198000.0);
  double w = 50.265;
  long k = 0;
  for (auto _ : state) {
    // A speed that wanders around rated so the branches are all taken.
    w = 50.265 + 0.5 * std::sin(0.01 * static_cast<double>(++k));
    benchmark::DoNotOptimize(c.step({w}));
  }
}
BENCHMARK(BM_BaselineControllerStep);

// One step of the paper's TurbineController (I&I estimator, thrust estimate, switching thrust
// controller, APC-pitch down-regulator) at a constrained 9 m/s operating point.
static void BM_TurbineControllerStep(benchmark::State& state) {
  Dtu d;
  control::TurbineController c(d.controller, d.turbine, 0.05);
  plant::TurbineDynamics dyn(d.turbine);
  const auto start = sim::trim_closed_loop(dyn, c, 9.0, 4.0e6, 450e3);
  const auto& y = start.state.outputs;
  control::TurbineMeasurement m{y.rotor_speed_rad_s, y.generator_speed_rad_s,
                                y.generator_torque_n_m, y.pitch_rad, y.electrical_power_w};
  c.initialise(m, 9.0, start.u_w);
  long k = 0;
  for (auto _ : state) {
    m.rotor_speed_rad_s =
        y.rotor_speed_rad_s * (1.0 + 1e-3 * std::sin(0.01 * static_cast<double>(++k)));
    benchmark::DoNotOptimize(c.step(m, {4.0e6, 450e3}));
  }
}
BENCHMARK(BM_TurbineControllerStep);

// Building a TurbineController (its down-regulator's tables and the feed-forward's steady thrust
// map): paid once per turbine at the start of a run.
static void BM_TurbineControllerConstruct(benchmark::State& state) {
  Dtu d;
  for (auto _ : state) {
    control::TurbineController c(d.controller, d.turbine, 0.05);
    benchmark::DoNotOptimize(&c);
  }
}
BENCHMARK(BM_TurbineControllerConstruct)->Unit(benchmark::kMillisecond);

// One Cp lookup of the C1 bicubic surface.
static void BM_PerformanceSurfaceCp(benchmark::State& state) {
  Dtu d;
  const auto& s = *d.turbine.performance;
  double pitch = 0.05, tsr = 7.0;
  for (auto _ : state) {
    pitch = pitch > 0.3 ? 0.01 : pitch + 1e-4;
    tsr = tsr > 11.0 ? 4.0 : tsr + 1e-3;
    benchmark::DoNotOptimize(s.cp(pitch, tsr));
  }
}
BENCHMARK(BM_PerformanceSurfaceCp);

// One 0.05 s plant step (CVODE restart + integration to the next sample) in a steady 13 m/s wind
// with the baseline controller closing the loop, so the integrator sees realistic command steps.
static void BM_PlantControlStep(benchmark::State& state) {
  Dtu d;
  control::BaselineController c(d.controller, d.turbine, 0.05);
  plant::TurbineDynamics dyn(d.turbine);
  const auto st = plant::trim(dyn, sim::baseline_operating_law(c), 13.0);
  plant::FarmPlant plant({dyn}, {core::make_constant(13.0)});
  plant.reset(0.0, {st.x.begin(), st.x.end()});
  c.initialise(st.outputs.generator_speed_rad_s, st.inputs.pitch_command_rad,
               st.inputs.torque_command_n_m);
  long k = 0;
  for (auto _ : state) {
    const auto y = plant.outputs(0);
    const auto u = c.step({y.generator_speed_rad_s});
    plant.set_commands(0, u.pitch_command_rad, u.torque_command_n_m);
    plant.advance_to(static_cast<double>(++k) * 0.05);
  }
  state.counters["rhs_per_step"] =
      static_cast<double>(plant.integrator().rhs_evaluations()) / static_cast<double>(k);
}
BENCHMARK(BM_PlantControlStep);

// The shipped turbulent scenario (600 s, 0.05 s step) end to end, without writing files.
static void BM_TurbulentScenario(benchmark::State& state) {
  const auto s = sim::load_scenario(config("scenarios/dtu10mw_turbulent.yaml"));
  for (auto _ : state)
    benchmark::DoNotOptimize(sim::run_scenario(s, sim::SeriesOutput::in_memory()));
  state.counters["real_time_factor"] = benchmark::Counter(
      s.duration_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TurbulentScenario)->Unit(benchmark::kMillisecond)->MinTime(2.0);

BENCHMARK_MAIN();
