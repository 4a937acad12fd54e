#include "farmsim/lib/nodes/farm_controller_node.h"

#include <spdlog/spdlog.h>

#include <limits>

#include "farm_controller/dispatch/farm_controller.h"
#include "farmsim/lib/farm_references.h"

namespace farm::sim {

FarmControllerNode::FarmControllerNode(const FarmScenario& s) : s_(s) {
  for (const auto& t : s.farm.turbines)
    rated_power_w_.push_back(t.type->dynamics->generator.rated_power_w);
  if (s.farm_controller) {
    controller_ = std::make_unique<farmctl::FarmController>(
        farmctl::FarmController::Parameters{*s.farm_controller, rated_power_w_, s.control_step_s});
    period_steps_ = s.farm_controller->period_steps;
  }
}

FarmControllerNode::~FarmControllerNode() = default;

transport::FarmReference FarmControllerNode::scenario_reference(std::size_t i, long k) const {
  const double t = static_cast<double>(k) * s_.control_step_s;
  const auto id = static_cast<std::uint16_t>(s_.farm.turbines[i].id);
  return {id, k, k, s_.references[i].power_w->at(t), thrust_limit_at(s_.references[i], k, t)};
}

std::vector<transport::FarmReference> FarmControllerNode::initial_references() const {
  std::vector<transport::FarmReference> out;
  for (std::size_t i = 0; i < s_.farm.turbines.size(); ++i) {
    if (controller_) {
      out.push_back({static_cast<std::uint16_t>(s_.farm.turbines[i].id), 0, 0, rated_power_w_[i],
                     std::numeric_limits<double>::infinity()});
    } else {
      out.push_back(scenario_reference(i, 0));
    }
  }
  return out;
}

FarmControllerNode::StepOutput FarmControllerNode::step(
    long k, const std::vector<transport::TurbineStatus>& statuses) {
  StepOutput out;
  const std::size_t n = s_.farm.turbines.size();
  if (!controller_) {
    for (std::size_t i = 0; i < n; ++i) {
      out.references.push_back(scenario_reference(i, k + 1));
      out.references.back().step = k;
    }
    return out;
  }
  farmctl::FarmController::Inputs in;
  in.step = k;
  for (const auto& st : statuses) {
    in.turbines.push_back(
        {st.power_w, st.available_power_w, static_cast<farmctl::TurbineMode>(st.mode), k, true});
  }
  const auto o = controller_->step(in);
  for (std::size_t i = 0; i < n; ++i) {
    out.references.push_back({static_cast<std::uint16_t>(s_.farm.turbines[i].id), k, k + 1,
                              o.dispatch.turbines[i].power_reference_w,
                              o.dispatch.turbines[i].thrust_limit_n});
  }
  out.status = transport::FarmStatus{k, o.demand.demand_w, o.dispatch.redistributed_w,
                                     controller_->demand().state().available_at_start_w};
  for (const auto& e : controller_->take_events()) {
    spdlog::warn("farm controller, step {}: {} (turbine index {}, value {})", e.step, e.what,
                 e.turbine, e.value);
  }
  return out;
}

}  // namespace farm::sim
