#pragma once
// AgentNode: one turbine agent's computation — the seed paper's TurbineController (switching
// thrust tracking on top of the APC-pitch down-regulator, I&I wind estimator) — with the
// lock-step interface: step k maps step k's measurement and the references in force at step k to
// step k's command and status. Driven by the in-process runner and by the turbine_agent service.
#include <cstdint>
#include <memory>
#include <utility>

#include "scenario/farm_scenario.h"
#include "transport/bus.h"

namespace farm::control {
class TurbineController;
}

namespace farm::sim {

class AgentNode {
 public:
  // turbine_id: the farm's turbine id (1-based); throws std::invalid_argument if the farm has none.
  AgentNode(const FarmScenario& scenario, std::uint16_t turbine_id);
  ~AgentNode();
  AgentNode(const AgentNode&) = delete;
  AgentNode& operator=(const AgentNode&) = delete;

  std::uint16_t turbine_id() const { return id_; }
  // Starts the controller at the plant's trim (its step-0 measurement and TurbineTrim).
  void initialise(const transport::TurbineTrim& trim, const transport::TurbineMeasurement& m0);
  // Step k: the references are those in force at k (the latest FarmReference effective at or
  // before k). Controller events (held measurements or references) are logged.
  std::pair<transport::TurbineCommand, transport::TurbineStatus> step(
      long k, const transport::TurbineMeasurement& m, const transport::FarmReference& reference);

  // Mode switches and the controller's own rejections, for the participant report.
  void fill_report(transport::ParticipantReport& report) const;

 private:
  std::uint16_t id_;
  std::unique_ptr<control::TurbineController> controller_;
};

}  // namespace farm::sim
