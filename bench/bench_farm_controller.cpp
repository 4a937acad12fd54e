// Farm controller step cost: one FarmController::step — demand, health, dispatch with
// redistribution, integral compensation and anti-windup — for N turbines, with a tenth of them
// thrust-limited (in thrust-tracking mode) so the redistribution path runs every step.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "farm_controller/dispatch/farm_controller.h"

namespace {

farm::farmctl::FarmController make(int n) {
  std::vector<int> ids;
  std::string health;
  for (int i = 1; i <= n; ++i) {
    ids.push_back(i);
    if (i % 10 == 1)
      health += "    - {turbine: " + std::to_string(i) +
                ", states: [{from_s: 0, thrust_limit_n: 450.0e3, label: damaged}]}\n";
  }
  const auto file =
      std::filesystem::temp_directory_path() / ("bench_fc_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << "name: bench\nduration_s: 3600\nfarm_controller:\n  period_steps: 1\n"
                         "  demand: {type: constant, value: "
                      << 4.0e6 * n << "}\n  dispatch: {split: proportional}\n  health:\n"
                      << health;
  auto config = farm::farmctl::load_dispatch_config(file, ids);
  std::filesystem::remove(file);
  return farm::farmctl::FarmController(
      farm::farmctl::FarmController::Parameters{config, std::vector<double>(n, 10.0e6), 0.05});
}

void BM_FarmControllerStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  auto fc = make(n);
  farm::farmctl::FarmController::Inputs in;
  for (int i = 0; i < n; ++i) {
    const bool limited = i % 10 == 0;
    in.turbines.push_back({limited ? 3.2e6 : 4.0e6, 6.0e6,
                           limited ? farm::farmctl::TurbineMode::kThrustTracking
                                   : farm::farmctl::TurbineMode::kPowerTracking,
                           0, true});
  }
  long k = 0;
  for (auto _ : state) {
    in.step = k;
    for (auto& t : in.turbines) t.step = k;
    benchmark::DoNotOptimize(fc.step(in));
    benchmark::DoNotOptimize(fc.take_events());
    ++k;
  }
  state.counters["turbines"] = n;
}
BENCHMARK(BM_FarmControllerStep)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace
