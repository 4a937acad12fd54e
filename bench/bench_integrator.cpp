// Farm plant integrator: the cost of one 0.05 s control step of a FarmPlant with CVODE's band
// and dense linear solvers against the block-diagonal one (plant/integrator/block_diagonal_*.h),
// side by side.
//
// N DTU 10 MW turbines trimmed at 7..14 m/s, each in its own rotor-effective Kaimal wind (TI 6 %)
// with its commands held at the trim (open loop), stepped 0.05 s at a time over a 10 s window
// that starts again from the trim, so every iteration sees the same stretch of wind.
//   farm_bench --benchmark_filter=BM_FarmPlantSolvers
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "farmsim/lib/simulation.h"
#include "plant/farm_plant.h"
#include "plant/inflow/kaimal_turbulence.h"
#include "plant/trim/steady_state.h"

using namespace farm;

namespace {

enum Solver { kBand = 0, kBlockDiagonal = 1, kDense = 2 };
const char* const kSolverNames[] = {"band", "block_diagonal", "dense"};

constexpr double kControlStepS = 0.05;
constexpr int kStepsPerWindow = 200;  // 10 s

struct PlantCase {
  std::vector<plant::TurbineDynamics> dynamics;
  std::vector<core::SignalPtr> winds;
  std::vector<double> x0;
  std::vector<plant::TurbineInputs> commands;

  explicit PlantCase(int n) {
    const auto dir = std::filesystem::path(FARM_SOURCE_DIR) / "configs";
    const auto turbine = core::load_turbine_config(dir / "turbines/dtu10mw.yaml");
    const auto controller_cfg =
        control::load_controller_config(dir / "controllers/dtu10mw.yaml", turbine);
    const control::BaselineController controller(controller_cfg, turbine, kControlStepS);
    const auto law = sim::baseline_operating_law(controller);
    const plant::TurbineDynamics dyn(turbine);
    std::vector<plant::SteadyState> trims;
    for (int j = 0; j < 8; ++j) trims.push_back(plant::trim(dyn, law, 7.0 + j));
    for (int i = 0; i < n; ++i) {
      dynamics.push_back(dyn);
      plant::KaimalParameters k;
      k.mean_wind_m_s = 7.0 + i % 8;
      k.turbulence_intensity = 0.06;
      k.rotor_radius_m = turbine.rotor.radius_m;
      k.duration_s = kStepsPerWindow * kControlStepS + 1.0;
      k.dt_s = 0.1;
      k.seed = 1000 + static_cast<std::uint64_t>(i);
      winds.push_back(plant::make_turbulent_wind(k));
      x0.insert(x0.end(), trims[i % 8].x.begin(), trims[i % 8].x.end());
      commands.push_back(trims[i % 8].inputs);
    }
  }

  plant::IntegratorOptions options(Solver s) const {
    auto o = plant::FarmPlant::options_for(dynamics, 1e-7);  // block-diagonal
    if (s != kBlockDiagonal) o.block_size = 0;
    if (s == kBand) o.band_half_width = plant::TurbineState::kSize - 1;
    return o;  // kDense: neither block nor band
  }

  void start(plant::FarmPlant& p) const {
    p.reset(0.0, x0);
    for (int i = 0; i < p.turbine_count(); ++i) {
      p.set_commands(i, commands[i].pitch_command_rad, commands[i].torque_command_n_m);
    }
  }
};

}  // namespace

static void BM_FarmPlantSolvers(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto solver = static_cast<Solver>(state.range(1));
  const PlantCase c(n);
  plant::FarmPlant p(c.dynamics, c.winds, c.options(solver));
  c.start(p);
  int k = 0;
  long steps = 0;
  for (auto _ : state) {
    if (k == kStepsPerWindow) {
      k = 0;
      c.start(p);
    }
    p.advance_to(++k * kControlStepS);
    benchmark::DoNotOptimize(p.state().data());
    ++steps;
  }
  state.SetLabel(kSolverNames[solver]);
  state.counters["turbines"] = n;
  state.counters["rhs_per_step"] =
      static_cast<double>(p.integrator().rhs_evaluations()) / static_cast<double>(steps);
  state.counters["cvode_steps_per_step"] =
      static_cast<double>(p.integrator().internal_steps()) / static_cast<double>(steps);
}
BENCHMARK(BM_FarmPlantSolvers)
    ->ArgNames({"turbines", "solver"})
    ->Args({10, kBand})
    ->Args({10, kBlockDiagonal})
    ->Args({10, kDense})
    ->Args({100, kBand})
    ->Args({100, kBlockDiagonal})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
