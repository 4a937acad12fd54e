// A thrust step rings the tower at its configured first fore-aft frequency.
#include <gtest/gtest.h>

#include <cmath>

#include "farmsim/lib/simulation.h"
#include "paths.h"
#include "plant/farm_plant.h"

using namespace farm;

namespace {
// Frequency of the oscillation of x around its mean, from its upward zero crossings
// (linearly interpolated).
double ring_frequency_hz(const std::vector<double>& t, const std::vector<double>& x) {
  const double mean = 0.0;
  std::vector<double> ups;
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (x[i - 1] < mean && x[i] >= mean) {
      ups.push_back(t[i - 1] + (mean - x[i - 1]) / (x[i] - x[i - 1]) * (t[i] - t[i - 1]));
    }
  }
  if (ups.size() < 4) return 0.0;
  return static_cast<double>(ups.size() - 1) / (ups.back() - ups.front());
}
}  // namespace

class TowerMode : public ::testing::TestWithParam<const char*> {};

TEST_P(TowerMode, ThrustStepRingsAtConfiguredFrequency) {
  const std::string name = GetParam();
  const auto turbine = core::load_turbine_config(test::config("turbines/" + name + ".yaml"));
  const auto controller_cfg =
      control::load_controller_config(test::config("controllers/" + name + ".yaml"), turbine);
  plant::TurbineDynamics dyn(turbine);
  // Open loop: trim at 8 m/s, then a wind step to 9 m/s with the commands frozen.
  control::BaselineController c(controller_cfg, turbine, 0.05);
  const auto st = plant::trim(dyn, sim::baseline_operating_law(c), 8.0);
  plant::FarmPlant plant({dyn}, {core::make_steps(8.0, {0.0}, {9.0})});
  plant.reset(0.0, {st.x.begin(), st.x.end()});
  plant.set_commands(0, st.inputs.pitch_command_rad, st.inputs.torque_command_n_m);
  std::vector<double> t, x;
  for (int k = 1; k <= 640; ++k) {  // 16 s at 40 Hz: the ring decays under aerodynamic damping
    plant.advance_to(k * 0.025);
    t.push_back(plant.time_s());
    x.push_back(plant.state()[plant::TurbineState::kTowerTopDisp]);
  }
  // Remove the slow drift of the rotor (its speed rises under frozen torque) with a centred
  // moving average over about one period, which cancels the ring itself.
  const std::size_t w =
      static_cast<std::size_t>(std::lround(0.5 / turbine.tower.frequency_hz / 0.025));
  std::vector<double> detrended(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const std::size_t lo = i >= w ? i - w : 0, hi = std::min(x.size() - 1, i + w);
    double m = 0;
    for (std::size_t j = lo; j <= hi; ++j) m += x[j];
    detrended[i] = x[i] - m / static_cast<double>(hi - lo + 1);
  }
  const double f = ring_frequency_hz(t, detrended);
  EXPECT_NEAR(f / turbine.tower.frequency_hz, 1.0, 0.05) << name << ": " << f << " Hz";
}

INSTANTIATE_TEST_SUITE_P(Turbines, TowerMode, ::testing::Values("dtu10mw", "nrel5mw"));
