#include "plant/node/plant_node.h"

#include <cmath>
#include <optional>

#include "plant/farm_plant.h"
#include "plant/inflow/farm_turbulence.h"
#include "plant/inflow/waked_wind.h"
#include "plant/node/closed_loop_trim.h"
#include "scenario/farm_references.h"
#include "turbine_agent/control/turbine_controller.h"

namespace farm::sim {

struct PlantNode::State {
  explicit State(const FarmScenario& s) : scenario(s) {}
  const FarmScenario& scenario;
  std::vector<plant::TurbineDynamics> dynamics;
  std::optional<plant::DynamicWakeCoupling> coupling;
  std::vector<std::shared_ptr<double>> ratios;
  std::vector<core::SignalPtr> winds;
  std::optional<plant::FarmPlant> plant;
  std::vector<transport::TurbineTrim> trims;
};

PlantNode::PlantNode(const FarmScenario& s) : s_(std::make_unique<State>(s)) {
  const double dt = s.control_step_s;
  const std::size_t n = s.farm.turbines.size();
  std::vector<plant::TurbinePlacement> placements;
  // The plant trims each turbine in closed loop, so it builds the turbine's controller for that
  // (and only for that): the agents run their own.
  std::vector<std::unique_ptr<control::TurbineController>> controllers;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = s.farm.turbines[i];
    placements.push_back({t.x_m, t.y_m, t.type->rotor_diameter_m, t.type->hub_height_m});
    s_->dynamics.emplace_back(*t.type->dynamics);
    controllers.push_back(std::make_unique<control::TurbineController>(
        s.controllers.at(i), s.controller_turbines.at(i), dt));
  }
  s_->coupling.emplace(plant::WakeModel(placements, s.farm.wake), s.wake_dynamics);
  auto& coupling = *s_->coupling;

  // Ambient rotor-effective wind per turbine: uniform (possibly stepped) or coherent turbulence.
  std::vector<core::SignalPtr> ambient;
  if (s.turbulent) {
    plant::FarmTurbulenceParameters p;
    p.mean_wind_m_s = s.wind_speed_m_s->at(0.0);
    p.turbulence_intensity = s.turbulence_intensity;
    p.length_scale_m = s.turbulence_length_scale_m;
    p.direction_deg = ambient_at(s, 0.0).direction_deg;
    for (const auto& t : s.farm.turbines) {
      p.x_m.push_back(t.x_m);
      p.y_m.push_back(t.y_m);
      p.rotor_radius_m.push_back(0.5 * t.type->rotor_diameter_m);
    }
    p.duration_s = s.duration_s;
    p.dt_s = dt;
    p.seed = s.seed;
    ambient = plant::make_farm_turbulence(p);
  } else {
    ambient.assign(n, s.wind_speed_m_s);
  }

  // Steady start of the whole farm, at the references in force at step 0 (the scenario's, or
  // the farm controller's first ones).
  const core::AmbientConditions a0 = ambient_at(s, 0.0);
  const auto start_refs = start_references(s);
  auto trim_at = [&](std::size_t i, double wind) {
    return trim_closed_loop(s_->dynamics[i], *controllers[i], wind, start_refs[i].power_w,
                            start_refs[i].thrust_limit_n);
  };
  std::vector<std::optional<std::pair<double, ClosedLoopTrim>>> steady_trims(n);
  const plant::WakeSolution steady = coupling.model().evaluate_steady(a0, [&](int i, double u) {
    steady_trims[i].emplace(u, trim_at(static_cast<std::size_t>(i), u));
    return steady_trims[i]->second.state.outputs.aero.ct;
  });
  for (std::size_t i = 0; i < n; ++i) {
    const double r = steady.rotor_wind_m_s[i] /
                     coupling.model().free_stream_rotor_wind_m_s(a0, static_cast<int>(i));
    s_->ratios.push_back(std::make_shared<double>(r));
    s_->winds.push_back(std::make_shared<plant::WakedWind>(ambient[i], s_->ratios.back()));
  }
  s_->plant.emplace(s_->dynamics, s_->winds);
  std::vector<double> x0;
  std::vector<double> ct0;
  for (std::size_t i = 0; i < n; ++i) {
    // The steady solve trimmed each turbine at its rotor wind; with turbulence or shear the wind
    // at t = 0 differs from it and the turbine is trimmed again where it really starts.
    const double w0 = s_->winds[i]->at(0.0);
    const ClosedLoopTrim start =
        steady_trims[i] && steady_trims[i]->first == w0 ? steady_trims[i]->second : trim_at(i, w0);
    x0.insert(x0.end(), start.state.x.begin(), start.state.x.end());
    ct0.push_back(start.state.outputs.aero.ct);
    s_->trims.push_back({static_cast<std::uint16_t>(s.farm.turbines[i].id), 0, w0, start.u_w,
                         start.demanded_power_w});
  }
  s_->plant->reset(0.0, x0);
  coupling.initialise(0.0, ct0);
}

PlantNode::~PlantNode() = default;

std::size_t PlantNode::turbine_count() const {
  return s_->trims.size();
}

const std::vector<transport::TurbineTrim>& PlantNode::trims() const {
  return s_->trims;
}

void PlantNode::outputs(long k, std::vector<transport::TurbineMeasurement>& measurements,
                        std::vector<transport::PlantTruth>& truths) {
  const FarmScenario& s = s_->scenario;
  const double t = static_cast<double>(k) * s.control_step_s;
  auto& plant = *s_->plant;
  if (k > 0 && k % s.wake_every == 0) {
    const auto& r = s_->coupling->update(t, ambient_at(s, t));
    for (std::size_t i = 0; i < r.size(); ++i) *s_->ratios[i] = r[i];
  }
  const std::size_t n = turbine_count();
  measurements.resize(n);
  truths.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int ii = static_cast<int>(i);
    const plant::TurbineOutputs y = plant.outputs(ii);
    const auto id = static_cast<std::uint16_t>(s.farm.turbines[i].id);
    measurements[i] = {id,
                       k,
                       y.rotor_speed_rad_s,
                       y.generator_speed_rad_s,
                       y.generator_torque_n_m,
                       y.pitch_rad,
                       y.electrical_power_w};
    truths[i] = {id,
                 k,
                 plant.wind_m_s(ii),
                 y.aero.thrust_n,
                 y.tower_base_moment_n_m,
                 y.aero.aero_torque_n_m,
                 y.tower_top_displacement_m,
                 plant.state()[i * plant::TurbineState::kSize + plant::TurbineState::kTowerTopVel],
                 y.aero.tip_speed_ratio,
                 y.aero.cp,
                 y.aero.ct};
    s_->coupling->filter_ct(ii, y.aero.ct, s.control_step_s);
  }
}

void PlantNode::advance(long k, const std::vector<transport::TurbineCommand>& commands) {
  auto& plant = *s_->plant;
  for (std::size_t i = 0; i < commands.size(); ++i) {
    plant.set_commands(static_cast<int>(i), commands[i].pitch_command_rad,
                       commands[i].torque_command_n_m);
  }
  plant.advance_to(static_cast<double>(k + 1) * s_->scenario.control_step_s);
}

void PlantNode::fill_report(transport::ParticipantReport& report) const {
  report.solver_rhs_evaluations =
      static_cast<std::uint64_t>(s_->plant->integrator().rhs_evaluations());
  report.solver_internal_steps =
      static_cast<std::uint64_t>(s_->plant->integrator().internal_steps());
}

}  // namespace farm::sim
