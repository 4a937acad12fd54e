// The per-turbine output channels: the tower-base fore-aft moment TwrBsMyt_kNm of a trimmed
// turbine is what its tower carries, the thrust at hub height, and the row's columns follow the
// channel names.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "paths.h"
#include "plant/trim/steady_state.h"
#include "recorder/results/turbine_channels.h"
#include "turbine_agent/control/baseline_controller.h"

using namespace farm;

namespace {

std::size_t column(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  EXPECT_NE(it, names.end()) << name;
  return static_cast<std::size_t>(it - names.begin());
}

// The baseline controller's steady behaviour: K omega^2 at fine pitch, constant power while
// pitching at its speed set-point.
plant::OperatingLaw baseline_law(const control::BaselineController& c) {
  plant::OperatingLaw op;
  op.fine_pitch_rad = c.config().pitch.fine_pitch_rad;
  op.pitch_setpoint_generator_speed_rad_s = c.config().pitch.setpoint_generator_speed_rad_s;
  op.torque_n_m = [&c](double w) { return c.torque_law().below_rated(w); };
  op.pitching_torque_n_m = [&c](double w) { return c.torque_law().constant_power(w); };
  return op;
}

}  // namespace

// Steady state: the tower sits at x_t = F_T / k, so the moment the model gives,
// M_yt = k x_t h_hub (no gravity, no tower mass), is F_T h_hub. DTU 10 MW, h_hub = 119 m: at
// 11 m/s (near peak thrust, about 1.5 MN) that is about 180 MN m; recorded in kN m beside the
// thrust in kN.
TEST(TurbineChannels, TowerBaseMomentIsThrustTimesHubHeightInSteadyState) {
  for (const char* name : {"dtu10mw", "nrel5mw"}) {
    const auto turbine =
        core::load_turbine_config(test::config("turbines/" + std::string(name) + ".yaml"));
    const auto controller_cfg = control::load_controller_config(
        test::config("controllers/" + std::string(name) + ".yaml"), turbine);
    const control::BaselineController controller(controller_cfg, turbine, 0.05);
    const plant::TurbineDynamics dyn(turbine);
    const auto names = sim::turbine_channel_names(false);
    const std::size_t moment = column(names, "TwrBsMyt_kNm"),
                      thrust = column(names, "RotThrust_kN");
    const double h = turbine.rotor.hub_height_m;
    for (double v : {6.0, 11.0, 18.0}) {
      const auto st = plant::trim(dyn, baseline_law(controller), v);
      const auto y = dyn.outputs(st.x.data(), st.inputs);
      std::vector<double> row;
      sim::append_turbine_row(row, 0.0, v, y, 0.0, control::TurbineControllerOutputs{}, false);
      ASSERT_EQ(row.size(), names.size());
      const double f_kn = st.outputs.aero.thrust_n * 1e-3;
      ASSERT_GT(f_kn, 100.0) << name << " at " << v << " m/s";
      EXPECT_DOUBLE_EQ(row[thrust], f_kn);
      EXPECT_NEAR(row[moment], f_kn * h, 1e-9 * f_kn * h)
          << name << " at " << v << " m/s: M " << row[moment] << " kN m, F h " << f_kn * h
          << " kN m";
    }
  }
}
