// `farmsim tune-estimator SCENARIO`: the I&I estimator's gains for a target error dynamics.
// Linearised at a greedy operating point, the estimation error obeys
//   J e'' + gamma k_v e' + beta k_v e = 0,  k_v = dT_aero/dv,
// so w_n^2 = beta k_v / J and 2 zeta w_n = gamma k_v / J
// (turbine_agent/control/ii_wind_speed_estimator.h).
#include <cmath>
#include <cstdio>

#include "farmsim/commands/command.h"
#include "farmsim/commands/validators.h"
#include "farmsim/lib/simulation.h"

namespace fs = std::filesystem;

namespace farm::cli {
namespace {

class TuneEstimatorCommand final : public Command {
 public:
  explicit TuneEstimatorCommand(CLI::App& parent)
      : Command(parent.add_subcommand("tune-estimator",
                                      "I&I gains for a target error dynamics at a wind speed")) {
    app_->add_option("scenario", scenario_file_, "scenario YAML")->required();
    app_->add_option("--wind-speed", wind_m_s_, "m/s (default 9)")
        ->check(finite_in(0.0, 50.0, "m/s", true));
    app_->add_option("--natural-frequency", natural_frequency_rad_s_, "rad/s (default 0.39)")
        ->check(finite_in(0.0, 10.0, "rad/s", true));
    app_->add_option("--damping", damping_ratio_, "(default 0.78)")
        ->check(finite_in(0.0, 5.0, "", true));
  }

  int run() override {
    const sim::Scenario s = sim::load_scenario(scenario_file_);
    control::TurbineController c(s.controller, s.turbine, s.control_step_s);
    const plant::TurbineDynamics turbine(s.turbine);
    const double wind = wind_m_s_, w_n = natural_frequency_rad_s_, zeta = damping_ratio_;
    const auto st = plant::trim(
        turbine, sim::operating_law(c.regulator(), s.turbine.generator.rated_power_w), wind);
    const double kv = c.estimator().torque_sensitivity_n_m_per_m_s(
        wind, st.outputs.rotor_speed_rad_s, st.outputs.pitch_rad);
    const double j = s.turbine.drivetrain_inertia_kg_m2();
    std::printf(
        "I&I tuning at %.1f m/s (greedy): k_v = %.4g N m/(m/s), J = %.4g kg m^2, J/k_v = %.1f s\n",
        wind, kv, j, j / kv);
    std::printf("  for w = %.3f rad/s, zeta = %.2f: gamma_m_rad = %.4g, beta_m_rad_s = %.4g\n", w_n,
                zeta, 2 * zeta * w_n * j / kv, w_n * w_n * j / kv);
    const double g = s.controller.wind_estimator.gamma_m_rad,
                 b = s.controller.wind_estimator.beta_m_rad_s;
    std::printf("  configured gamma = %g, beta = %g: w = %.3f rad/s, zeta = %.2f\n", g, b,
                std::sqrt(b * kv / j), g * kv / j / (2 * std::sqrt(b * kv / j)));
    return 0;
  }

 private:
  fs::path scenario_file_;
  double wind_m_s_ = 9.0, natural_frequency_rad_s_ = 0.39, damping_ratio_ = 0.78;
};

}  // namespace

std::unique_ptr<Command> add_tune_estimator_command(CLI::App& app) {
  return std::make_unique<TuneEstimatorCommand>(app);
}

}  // namespace farm::cli
