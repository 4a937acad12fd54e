#include "farmsim/lib/simulation.h"

#include <cmath>
#include <numbers>

#include "farmsim/lib/summary.h"
#include "plant/farm_plant.h"

namespace farm::sim {

namespace {
constexpr double kRadSToRpm = 30.0 / std::numbers::pi;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

const std::vector<std::string> kChannels = {
    "Time_s",       "Wind_m_s",      "RotSpeed_rpm", "GenSpeed_rpm", "GenPwr_kW",
    "RotThrust_kN", "BldPitch_deg",  "BldPitchC_deg", "GenTq_kNm",  "GenTqC_kNm",
    "RotTorq_kNm",  "TwrBsMyt_kNm",  "TTDspFA_m",    "TTVelFA_m_s", "RtTSR",
    "RtAeroCp",     "RtAeroCt",      "Region"};
}  // namespace

plant::OperatingLaw baseline_operating_law(const control::BaselineController& controller) {
  const control::TorqueLaw& law = controller.torque_law();
  plant::OperatingLaw op;
  op.fine_pitch_rad = controller.config().pitch.fine_pitch_rad;
  op.pitch_setpoint_generator_speed_rad_s = controller.config().pitch.setpoint_generator_speed_rad_s;
  op.torque_n_m = [&law](double w) { return law.below_rated(w); };
  op.pitching_torque_n_m = [&law](double w) { return law.constant_power(w); };
  return op;
}

RunResult run_scenario(const Scenario& s, const ProgressCallback& progress) {
  const double dt = s.control_step_s;
  control::BaselineController controller(s.controller, s.turbine, dt);

  std::vector<plant::TurbineDynamics> turbines{plant::TurbineDynamics(s.turbine)};
  plant::FarmPlant plant(std::move(turbines), {s.wind});
  const plant::SteadyState trim =
      plant::trim(plant.turbine(0), baseline_operating_law(controller), s.wind->at(0.0));
  plant.reset(0.0, {trim.x.begin(), trim.x.end()});
  controller.initialise(trim.outputs.generator_speed_rad_s, trim.inputs.pitch_command_rad,
                        trim.inputs.torque_command_n_m);

  TimeSeries series(kChannels);
  for (long k = 0; k <= s.steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const plant::TurbineOutputs y = plant.outputs(0);
    const control::BaselineOutputs u = controller.step({y.generator_speed_rad_s});
    plant.set_commands(0, u.pitch_command_rad, u.torque_command_n_m);
    if (k % s.output_every == 0) {
      const auto& x = plant.state();
      series.append({t,
                     plant.wind_m_s(0),
                     y.rotor_speed_rad_s * kRadSToRpm,
                     y.generator_speed_rad_s * kRadSToRpm,
                     y.electrical_power_w * 1e-3,
                     y.aero.thrust_n * 1e-3,
                     y.pitch_rad * kRadToDeg,
                     u.pitch_command_rad * kRadToDeg,
                     y.generator_torque_n_m * 1e-3,
                     u.torque_command_n_m * 1e-3,
                     y.aero.aero_torque_n_m * 1e-3,
                     y.tower_base_moment_n_m * 1e-3,
                     y.tower_top_displacement_m,
                     x[plant::TurbineState::kTowerTopVel],
                     y.aero.tip_speed_ratio,
                     y.aero.cp,
                     y.aero.ct,
                     u.region});
    }
    if (k < s.steps) plant.advance_to(static_cast<double>(k + 1) * dt);
    if (progress) progress(k, s.steps);
  }

  RunResult r{std::move(series), {}, trim};
  r.summary = summarise(s, r.series);
  r.summary["controller"]["rejected_inputs"] = controller.state().rejected_inputs;
  r.summary["solver"] = {{"rhs_evaluations", plant.integrator().rhs_evaluations()},
                         {"internal_steps", plant.integrator().internal_steps()}};
  return r;
}

}  // namespace farm::sim
