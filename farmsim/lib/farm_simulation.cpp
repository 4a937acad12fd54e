#include "farmsim/lib/farm_simulation.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include <tuple>

#include "farm_controller/node/farm_controller_node.h"
#include "plant/node/plant_node.h"
#include "recorder/node/recorder.h"
#include "turbine_agent/node/agent_node.h"

namespace farm::sim {

FarmRunResult run_farm_scenario(const FarmScenario& s, const SeriesOutput& output,
                                const std::function<void(long, long)>& progress) {
  // The four blocks of the lock-step co-simulation, called in the order the protocol's data
  // flow imposes (plant(k) -> agents(k) -> farm controller(k) -> plant advances to k + 1), so
  // this gives what the multi-process run over DDS gives, bit for bit.
  PlantNode plant(s);
  const std::size_t n = plant.turbine_count();
  std::vector<std::unique_ptr<AgentNode>> agents;
  for (const auto& t : s.farm.turbines)
    agents.push_back(std::make_unique<AgentNode>(s, static_cast<std::uint16_t>(t.id)));
  FarmControllerNode farm_controller(s);
  Recorder recorder(s, output);

  std::vector<transport::TurbineMeasurement> m;
  std::vector<transport::PlantTruth> truth;
  std::vector<transport::TurbineCommand> commands(n);
  std::vector<transport::TurbineStatus> statuses(n);
  std::vector<transport::FarmReference> references = farm_controller.initial_references();
  plant.outputs(0, m, truth);
  for (std::size_t i = 0; i < n; ++i) agents[i]->initialise(plant.trims()[i], m[i]);
  for (long k = 0; k <= s.steps; ++k) {
    if (k > 0) plant.outputs(k, m, truth);
    for (std::size_t i = 0; i < n; ++i)
      std::tie(commands[i], statuses[i]) = agents[i]->step(k, m[i], references[i]);
    std::optional<transport::FarmStatus> farm_status;
    if (farm_controller.steps_at(k)) {
      auto out = farm_controller.step(k, statuses);
      references = std::move(out.references);
      farm_status = out.status;
    }
    recorder.add(k, m, truth, commands, statuses, farm_status ? &*farm_status : nullptr);
    if (k < s.steps) plant.advance(k, commands);
    if (progress) progress(k, s.steps);
  }
  std::vector<transport::ParticipantReport> reports(n + 1);
  reports[0].role = transport::Role::kPlant;
  plant.fill_report(reports[0]);
  for (std::size_t i = 0; i < n; ++i) {
    reports[i + 1].role = transport::Role::kAgent;
    reports[i + 1].turbine_id = agents[i]->turbine_id();
    agents[i]->fill_report(reports[i + 1]);
  }
  return recorder.finish(reports, true);
}

}  // namespace farm::sim
