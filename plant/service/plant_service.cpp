// The plant's lock-step loop: step k's measurements out, every agent's command of step k in,
// then the records of step k to the recorder and the integration to k + 1.
#include "plant/service/plant_service.h"

#include <string>
#include <vector>

#include "plant/node/plant_node.h"
#include "scenario/farm_references.h"
#include "transport/lockstep/plant_records.h"
#include "transport/lockstep/step_inbox.h"
#include "transport/service/loop_support.h"

namespace farm::sim {

using transport::Topic;
using namespace transport::lockstep;
using namespace transport::service;

void run_plant_service(Participant& p, const FarmScenario& s, const ServiceSettings& st) {
  if (st.real_time) return run_plant_real_time(p, s, st);
  auto& bus = p.bus();
  const auto ids = turbine_ids(s);
  const std::size_t n = ids.size();
  // The trim (the farm's steady start) comes first, so that the run's deadlines never include it.
  PlantNode plant(s);
  bus.subscribe(Topic::kTurbineCommand);
  bus.advertise(Topic::kTurbineMeasurement);
  bus.advertise(Topic::kPlantRecord);
  bus.advertise(Topic::kTurbineTrim);
  // With per-turbine routing (BusOptions::turbines) the counts are per turbine's writer: its
  // agent; otherwise one writer has every agent. The recorder reads the PlantRecords.
  const bool routed = !bus.options().turbines.empty();
  p.join({{Topic::kTurbineCommand, true, n},
          {Topic::kTurbineMeasurement, false, routed ? 1 : n},
          {Topic::kPlantRecord, false, 1},
          {Topic::kTurbineTrim, false, routed ? 1 : n}},
         st.start_timeout, agent_roles(ids));
  const auto start = p.wait_start(st.start_timeout);
  check_start(p, start,
              {s.steps, n, control_step_ns(s), reference_period_steps(s), /*real_time=*/false});

  RejectionCounts counts;
  StepInbox<transport::TurbineCommand> commands("plant", ids, ids, check_command, counts);
  commands.expect_writers(p.roster().writers_of(transport::Role::kAgent));
  std::vector<transport::Received<transport::TurbineCommand>> scratch;
  std::vector<transport::TurbineMeasurement> m;
  std::vector<transport::PlantTruth> truth;
  std::vector<transport::PlantRecord> records;
  for (const auto& trim : plant.trims()) bus.publish(trim);
  plant.outputs(0, m, truth);
  for (const auto& mi : m) bus.publish(mi);
  long k = 0;
  p.run_steps([&] { drain_into(bus, scratch, commands); }, [&] { return commands.complete(k); },
              [&] {
                const auto cmd = commands.take(k);
                pack_plant_records(k, m, cmd, truth, records);
                // The agents' measurements first: they are the next step's critical path, the
                // records (for the recorder) are not.
                if (k < s.steps) {
                  plant.advance(k, cmd);
                  plant.outputs(k + 1, m, truth);
                  for (const auto& mi : m) bus.publish(mi);
                }
                bus.publish_all(records);
                return ++k <= s.steps;
              },
              st.step_timeout, [&] { return k; },
              [&] {
                return "plant: no TurbineCommand from turbine " + id_list(commands.missing(k)) +
                       " for step " + std::to_string(k);
              });
  transport::ParticipantReport report;
  plant.fill_report(report);
  counts.add_to(report);
  p.finish(report, s.steps, st.step_timeout);
}

}  // namespace farm::sim
