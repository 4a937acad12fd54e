#include "turbine_agent/node/agent_node.h"

#include <spdlog/spdlog.h>

#include <stdexcept>
#include <string>

#include "turbine_agent/control/turbine_controller.h"

namespace farm::sim {

namespace {
std::size_t index_of(const FarmScenario& s, std::uint16_t id) {
  for (std::size_t i = 0; i < s.farm.turbines.size(); ++i)
    if (s.farm.turbines[i].id == id) return i;
  throw std::invalid_argument("turbine " + std::to_string(id) + " is not in farm '" + s.farm.name +
                              "' (it has turbines 1.." + std::to_string(s.farm.turbines.size()) +
                              ")");
}

control::TurbineMeasurement measurement(const transport::TurbineMeasurement& m) {
  return {m.rotor_speed_rad_s, m.generator_speed_rad_s, m.generator_torque_n_m, m.pitch_rad,
          m.electrical_power_w};
}
}  // namespace

AgentNode::AgentNode(const FarmScenario& s, std::uint16_t turbine_id) : id_(turbine_id) {
  const std::size_t i = index_of(s, turbine_id);
  controller_ = std::make_unique<control::TurbineController>(
      s.controllers.at(i), s.controller_turbines.at(i), s.control_step_s);
}

AgentNode::~AgentNode() = default;

void AgentNode::initialise(const transport::TurbineTrim& trim,
                           const transport::TurbineMeasurement& m0) {
  controller_->initialise(measurement(m0), trim.wind_m_s, trim.u_w);
}

std::pair<transport::TurbineCommand, transport::TurbineStatus> AgentNode::step(
    long k, const transport::TurbineMeasurement& m, const transport::FarmReference& reference) {
  const control::TurbineControllerOutputs o =
      controller_->step(measurement(m), {reference.power_reference_w, reference.thrust_limit_n});
  for (const auto& e : controller_->take_events()) {
    spdlog::warn("turbine {}, step {}: rejected {} (got {})", id_, e.step, e.what, e.value);
  }
  transport::TurbineCommand command{id_, k, o.pitch_command_rad, o.torque_command_n_m};
  transport::TurbineStatus status;
  status.turbine_id = id_;
  status.step = k;
  status.power_reference_w = o.power_reference_w;
  status.demanded_power_w = o.demanded_power_w;
  status.u_w = o.u_w;
  status.power_w = m.electrical_power_w;
  status.thrust_estimate_n = o.thrust_estimate_n;
  status.wind_estimate_m_s = o.wind_estimate_m_s;
  status.thrust_limit_n = o.thrust_limit_n;
  status.mode = static_cast<std::uint8_t>(o.mode);
  status.greedy = o.greedy;
  status.available_power_w = o.available_power_w;
  status.region = o.region;
  return {command, status};
}

void AgentNode::fill_report(transport::ParticipantReport& report) const {
  report.mode_switches = static_cast<std::uint32_t>(controller_->mode_switches());
  report.controller_rejections = static_cast<std::uint32_t>(controller_->rejected_references() +
                                                            controller_->rejected_measurements());
}

}  // namespace farm::sim
