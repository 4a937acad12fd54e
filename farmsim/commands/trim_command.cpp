// `farmsim trim SCENARIO --wind-speed V...`: the steady operating point of the scenario's turbine
// under its baseline controller at each wind speed.
#include <cstdio>
#include <numbers>

#include "farmsim/commands/command.h"
#include "farmsim/commands/validators.h"
#include "farmsim/lib/simulation.h"

namespace fs = std::filesystem;

namespace farm::cli {
namespace {

class TrimCommand final : public Command {
 public:
  explicit TrimCommand(CLI::App& parent)
      : Command(parent.add_subcommand("trim",
                                      "print the steady operating points of a scenario's "
                                      "turbine")) {
    app_->add_option("scenario", scenario_file_, "scenario YAML")->required();
    app_->add_option("--wind-speed", winds_m_s_, "wind speeds, m/s")
        ->required()
        ->check(finite_in(0.0, 50.0, "m/s", true));
  }

  int run() override {
    const sim::Scenario s = sim::load_scenario(scenario_file_);
    control::BaselineController controller(s.controller, s.turbine, s.control_step_s);
    const plant::TurbineDynamics turbine(s.turbine);
    std::printf("%8s %10s %10s %10s %10s %10s %8s\n", "wind_m_s", "rotor_rpm", "pitch_deg",
                "power_kW", "thrust_kN", "tsr", "region");
    for (double v : winds_m_s_) {
      const auto st = plant::trim(turbine, sim::baseline_operating_law(controller), v);
      std::printf("%8.2f %10.4f %10.4f %10.1f %10.1f %10.4f %8s\n", v,
                  st.outputs.rotor_speed_rad_s * 30 / std::numbers::pi,
                  st.outputs.pitch_rad * 180 / std::numbers::pi,
                  st.outputs.electrical_power_w / 1e3, st.outputs.aero.thrust_n / 1e3,
                  st.outputs.aero.tip_speed_ratio, st.pitching ? "pitch" : "torque");
    }
    return 0;
  }

 private:
  fs::path scenario_file_;
  std::vector<double> winds_m_s_;
};

}  // namespace

std::unique_ptr<Command> add_trim_command(CLI::App& app) {
  return std::make_unique<TrimCommand>(app);
}

}  // namespace farm::cli
