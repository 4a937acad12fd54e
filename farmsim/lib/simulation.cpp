#include "farmsim/lib/simulation.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "farmsim/lib/loop_identification.h"
#include "plant/farm_plant.h"
#include "plant/trim/root_solver.h"
#include "recorder/results/summary.h"
#include "recorder/results/turbine_channels.h"

namespace farm::sim {

namespace {
// The paper's gain is designed on a first-order G(s) that is not this plant: say what margins it
// has on the identified loop at the scenario's start.
void warn_paper_design(const Scenario& s) {
  const double v = s.wind->at(0.0);
  const control::TurbineController c(s.controller, s.turbine, s.control_step_s);
  const double p = std::min(s.power_reference_w->at(0.0), 0.8 * c.available_power_w(v));
  try {
    LoopIdentificationSetup su;
    su.dt_s = s.control_step_s;
    const auto r = identify_loop(s.turbine, s.controller, {v, p}, su, false);
    const auto [kp, ki] = c.thrust_gains(v);
    const auto m = thrust_loop_margins(s.turbine, s.controller, r, kp, ki, su.dt_s);
    spdlog::warn(
        "{}: thrust_control.model: paper (K_P = {:.3g}, K_I = {:.4g} W/(N s), no feed-forward) has "
        "GM {:.1f} dB and PM {:.1f} deg on this plant's loop at {:.1f} m/s, {:.2f} MW (needs GM >= "
        "6 dB, PM >= 45 deg; farmsim identify)",
        s.controller.file.string(), kp, ki, m.gain_margin_db, m.phase_margin_deg, v, p / 1e6);
  } catch (const std::exception& e) {
    spdlog::warn(
        "{}: thrust_control.model: paper: its margins on this plant could not be "
        "identified at the start ({})",
        s.controller.file.string(), e.what());
  }
}
}  // namespace

RunResult run_scenario(const Scenario& s, const SeriesOutput& output,
                       const ProgressCallback& progress) {
  const double dt = s.control_step_s;
  if (s.controller.thrust.model == "paper" && s.thrust_limit_n) warn_paper_design(s);
  control::TurbineController controller(s.controller, s.controller_turbine, dt);

  std::vector<plant::TurbineDynamics> turbines{plant::TurbineDynamics(s.turbine)};
  plant::FarmPlant plant(std::move(turbines), {s.wind});
  const double wind0 = s.wind->at(0.0);
  const bool with_limit = static_cast<bool>(s.thrust_limit_n);
  const ClosedLoopTrim start = trim_closed_loop(
      plant.turbine(0), controller, wind0, s.power_reference_w->at(0.0),
      with_limit ? s.thrust_limit_n->at(0.0) : std::numeric_limits<double>::infinity());
  const plant::SteadyState& trim = start.state;
  plant.reset(0.0, {trim.x.begin(), trim.x.end()});
  const auto measure = [&plant]() {
    const plant::TurbineOutputs y = plant.outputs(0);
    return std::pair{
        y, control::TurbineMeasurement{y.rotor_speed_rad_s, y.generator_speed_rad_s,
                                       y.generator_torque_n_m, y.pitch_rad, y.electrical_power_w}};
  };
  controller.initialise(measure().second, wind0, start.u_w);

  TimeSeries series(turbine_channel_names(with_limit), output.storage(kSingleTurbineCsvName));
  TurbineMetrics metrics(dt);
  std::vector<double> row;
  for (long k = 0; k <= s.steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const auto [y, m] = measure();
    const control::TurbineReferences ref{
        s.power_reference_w->at(t),
        with_limit ? s.thrust_limit_n->at(t) : std::numeric_limits<double>::infinity()};
    const control::TurbineControllerOutputs u = controller.step(m, ref);
    metrics.add(y.electrical_power_w, y.aero.thrust_n, u.thrust_estimate_n, y.tower_base_moment_n_m,
                y.pitch_rad, plant.wind_m_s(0), u.wind_estimate_m_s, u.thrust_limit_n);
    for (const auto& e : controller.take_events()) {
      spdlog::warn("turbine 1, step {}: rejected {} (got {})", e.step, e.what, e.value);
    }
    plant.set_commands(0, u.pitch_command_rad, u.torque_command_n_m);
    if (k % s.output_every == 0) {
      row.clear();
      append_turbine_row(row, t, plant.wind_m_s(0), y,
                         plant.state()[plant::TurbineState::kTowerTopVel], u, with_limit);
      series.append(row);
    }
    if (k < s.steps) plant.advance_to(static_cast<double>(k + 1) * dt);
    if (progress) progress(k, s.steps);
  }

  series.close_csv();
  RunResult r{std::move(series), {}, trim};
  nlohmann::json t = metrics.json(s.duration_s);
  t["id"] = 1;
  t["type"] = s.turbine.name;
  t["mode_switches"] = controller.mode_switches();
  t["rejected_references"] = controller.rejected_references();
  t["rejected_measurements"] = controller.rejected_measurements();
  r.summary["turbines"] = nlohmann::json::array({t});
  r.summary["duration_s"] = s.duration_s;
  r.summary["control_step_s"] = s.control_step_s;
  r.summary["steps"] = s.steps;
  r.summary["channels"] = channel_statistics(r.series);
  const auto [kp0, ki0] = controller.thrust_gains(wind0);
  r.summary["thrust_controller"] = {{"model", s.controller.thrust.model},
                                    {"kp_W_per_N", kp0},
                                    {"ki_W_per_N_s", ki0},
                                    {"feedforward", controller.thrust_map() != nullptr},
                                    {"thrust_margin", s.controller.thrust.thrust_margin}};
  r.summary["solver"] = {{"rhs_evaluations", plant.integrator().rhs_evaluations()},
                         {"internal_steps", plant.integrator().internal_steps()}};
  return r;
}

}  // namespace farm::sim
