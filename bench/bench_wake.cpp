// Benchmarks of the steady wake model (plant/wake/wake_model.h).
//   build/bench/farm_bench --benchmark_filter=Wake
// Farm: 10 x 10 grid at 5 D of DTU-10MW-sized rotors (D = 178.3 m, HH = 119 m), FLORIS "gauss"
// (or "jensen") with the FLORIS defaults (3 x 3 rotor points, sosfs, Crespo-Hernandez), 12 m/s,
// TI 0.06, shear 0.12.
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <string>
#include <utility>
#include <vector>

#include "plant/wake/wake_model.h"

using namespace farm;

namespace {

constexpr double kD = 178.3;
constexpr double kHub = 119.0;

plant::WakeModel grid_farm(const std::string& velocity_model) {
  std::vector<plant::TurbinePlacement> layout;
  for (int r = 0; r < 10; ++r) {
    for (int c = 0; c < 10; ++c) layout.push_back({c * 5.0 * kD, r * 5.0 * kD, kD, kHub});
  }
  core::WakeSettings s;
  s.velocity_model = velocity_model;
  return plant::WakeModel(std::move(layout), s);
}

// A DTU-10MW-like thrust curve: 0.8 below rated (11.4 m/s), then 0.8 (11.4/U)^2.
double ct_curve(int, double u_m_s) {
  return u_m_s < 11.4 ? 0.8 : 0.8 * (11.4 / u_m_s) * (11.4 / u_m_s);
}

core::AmbientConditions ambient(double direction_deg) {
  core::AmbientConditions a;
  // Above rated in the free stream and below it in the wakes, so both branches of Ct(U) run.
  a.wind_speed_m_s = 12.0;
  a.direction_deg = direction_deg;
  a.turbulence_intensity = 0.06;
  a.shear_exponent = 0.12;
  return a;
}

// 100 directions (0 to 356.4 deg in 3.6 deg steps), one steady solve each: 10^4
// turbine-evaluations per iteration (target >= 50,000 per s, i.e. < 0.2 s per iteration).
void steady_rose(benchmark::State& state, const std::string& model) {
  const auto farm = grid_farm(model);
  double sink = 0;
  for (auto _ : state) {
    for (int k = 0; k < 100; ++k) {
      const auto s = farm.evaluate_steady(ambient(3.6 * k), ct_curve);
      sink += s.rotor_wind_m_s[static_cast<std::size_t>(k)];
    }
    benchmark::DoNotOptimize(sink);
  }
  state.counters["turbine_evaluations_per_s"] =
      benchmark::Counter(1e4, benchmark::Counter::kIsIterationInvariantRate);
}

// One evaluate() with a full delayed-Ct matrix: the dynamic plant's cost per wake step. Every
// entry differs, so no per-source wake can be reused across targets (the worst case).
void evaluate_once(benchmark::State& state, const std::string& model) {
  const auto farm = grid_farm(model);
  Eigen::MatrixXd ct(100, 100);
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j) ct(i, j) = 0.70 + 0.01 * ((7 * i + 3 * j) % 11);
  }
  const auto amb = ambient(273.6);
  for (auto _ : state) {
    auto s = farm.evaluate(amb, ct);
    benchmark::DoNotOptimize(s.rotor_wind_m_s.data());
  }
  state.counters["turbine_evaluations_per_s"] =
      benchmark::Counter(100, benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

static void BM_WakeSteady100x100(benchmark::State& state) {
  steady_rose(state, "gauss");
}
BENCHMARK(BM_WakeSteady100x100)->Unit(benchmark::kMillisecond);

static void BM_WakeSteady100x100Jensen(benchmark::State& state) {
  steady_rose(state, "jensen");
}
BENCHMARK(BM_WakeSteady100x100Jensen)->Unit(benchmark::kMillisecond);

static void BM_WakeEvaluate100(benchmark::State& state) {
  evaluate_once(state, "gauss");
}
BENCHMARK(BM_WakeEvaluate100)->Unit(benchmark::kMicrosecond);
