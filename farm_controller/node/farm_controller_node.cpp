#include "farm_controller/node/farm_controller_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>

#include "farm_controller/dispatch/farm_controller.h"
#include "scenario/farm_references.h"

namespace farm::sim {

FarmControllerNode::FarmControllerNode(const FarmScenario& s, bool real_time) : s_(s) {
  for (const auto& t : s.farm.turbines)
    rated_power_w_.push_back(t.type->dynamics->generator.rated_power_w);
  if (s.farm_controller) {
    farmctl::DispatchConfig config = *s.farm_controller;
    if (real_time) config.dispatch.lost_power_fraction = s.real_time.safe_power_fraction;
    controller_ = std::make_unique<farmctl::FarmController>(
        farmctl::FarmController::Parameters{config, rated_power_w_, s.control_step_s});
    // The agents start on initial_references(): rated power.
    controller_->set_references_in_force(rated_power_w_);
  }
  period_steps_ = sim::reference_period_steps(s);
}

FarmControllerNode::~FarmControllerNode() = default;

transport::FarmReference FarmControllerNode::scenario_reference(std::size_t i, long k) const {
  const double t = static_cast<double>(k) * s_.control_step_s;
  const auto id = static_cast<std::uint16_t>(s_.farm.turbines[i].id);
  return {id, k, k, s_.references[i].power_w->at(t), thrust_limit_at(s_.references[i], k, t)};
}

transport::FarmReference FarmControllerNode::relayed_reference(std::size_t i, long from,
                                                               long max_hold_steps,
                                                               long last_step) const {
  auto r = scenario_reference(i, from);
  r.step = from - 1;
  auto same = [&r](const transport::FarmReference& o) {
    return std::bit_cast<std::uint64_t>(o.power_reference_w) ==
               std::bit_cast<std::uint64_t>(r.power_reference_w) &&
           std::bit_cast<std::uint64_t>(o.thrust_limit_n) ==
               std::bit_cast<std::uint64_t>(r.thrust_limit_n);
  };
  const long end = std::min(from + max_hold_steps, last_step + 1);  // exclusive
  long k = from + 1;
  while (k < end && same(scenario_reference(i, k))) ++k;
  r.hold_steps = static_cast<std::uint32_t>(k - from);
  return r;
}

std::vector<transport::FarmReference> FarmControllerNode::initial_references() const {
  std::vector<transport::FarmReference> out;
  const auto start = start_references(s_);
  for (std::size_t i = 0; i < start.size(); ++i)
    out.push_back({static_cast<std::uint16_t>(s_.farm.turbines[i].id), 0, 0, start[i].power_w,
                   start[i].thrust_limit_n});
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
  std::vector<farmctl::TurbineStatus> turbines;
  for (const auto& st : statuses) {
    turbines.push_back(
        {st.power_w, st.available_power_w, static_cast<farmctl::TurbineMode>(st.mode), k, true});
  }
  return dispatch(k, turbines);
}

FarmControllerNode::StepOutput FarmControllerNode::step_latest(
    long k, const std::vector<std::optional<transport::TurbineStatus>>& latest) {
  if (!controller_) return step(k, {});
  std::vector<farmctl::TurbineStatus> turbines;
  for (const auto& st : latest) {
    if (st) {
      turbines.push_back({st->power_w, st->available_power_w,
                          static_cast<farmctl::TurbineMode>(st->mode), static_cast<long>(st->step),
                          true});
    } else {
      turbines.push_back({0.0, 0.0, farmctl::TurbineMode::kPowerTracking, k, false});
    }
  }
  return dispatch(k, turbines);
}

FarmControllerNode::StepOutput FarmControllerNode::dispatch(
    long k, const std::vector<farmctl::TurbineStatus>& turbines) {
  StepOutput out;
  const std::size_t n = s_.farm.turbines.size();
  farmctl::FarmController::Inputs in;
  in.step = k;
  in.turbines = turbines;
  const auto o = controller_->step(in);
  for (std::size_t i = 0; i < n; ++i) {
    // Held until the next dispatch takes effect, M steps later.
    out.references.push_back({static_cast<std::uint16_t>(s_.farm.turbines[i].id), k, k + 1,
                              o.dispatch.turbines[i].power_reference_w,
                              o.dispatch.turbines[i].thrust_limit_n,
                              static_cast<std::uint32_t>(period_steps_)});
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
