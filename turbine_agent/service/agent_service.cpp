// A turbine agent's lock-step loop and the join both modes share.
#include "turbine_agent/service/agent_service.h"

#include <signal.h>
#include <spdlog/spdlog.h>

#include <string>
#include <vector>

#include "scenario/farm_references.h"
#include "transport/lockstep/step_inbox.h"
#include "transport/service/loop_support.h"
#include "turbine_agent/node/agent_node.h"

namespace farm::sim {

using transport::Topic;
using namespace transport::lockstep;
using namespace transport::service;

transport::Start join_agent(Participant& p, const FarmScenario& s, const ServiceSettings& st) {
  auto& bus = p.bus();
  bus.subscribe(Topic::kTurbineMeasurement);
  bus.subscribe(Topic::kTurbineTrim);
  bus.subscribe(Topic::kFarmReference);
  bus.advertise(Topic::kTurbineCommand);
  bus.advertise(Topic::kTurbineStatus);
  p.join({{Topic::kTurbineMeasurement, true, 1},
          {Topic::kTurbineTrim, true, 1},
          {Topic::kFarmReference, true, 1},
          // the plant; in real time also the recorder (it lists late commands per turbine)
          {Topic::kTurbineCommand, false, st.real_time ? 2u : 1u},
          // the farm controller and the observers; in real time also the recorder (lock-step's
          // gets the statuses from the farm controller, in StatusRecords)
          {Topic::kTurbineStatus, false,
           (st.real_time ? 2u : 1u) + static_cast<std::size_t>(st.observers)}},
         st.start_timeout,
         // the writers of its inputs: measurements and trims, references
         {{transport::Role::kPlant, 0}, {transport::Role::kFarmController, 0}});
  const auto start = p.wait_start(st.start_timeout);
  check_start(p, start,
              {s.steps, s.farm.turbines.size(), control_step_ns(s), reference_period_steps(s),
               st.real_time});
  return start;
}

void run_agent_service(Participant& p, const FarmScenario& s, const ServiceSettings& st) {
  if (st.real_time) return run_agent_real_time(p, s, st);
  auto& bus = p.bus();
  const auto ids = turbine_ids(s);
  const std::uint16_t id = p.identity().turbine_id;
  AgentNode agent(s, id);
  const long period_steps = reference_period_steps(s);
  join_agent(p, s, st);

  RejectionCounts counts;
  const std::string owner = p.identity().name;
  StepInbox<transport::TurbineMeasurement> measurements(owner, {id}, ids, check_measurement,
                                                        counts);
  StepInbox<transport::TurbineTrim> trims(owner, {id}, ids, {}, counts);
  StepInbox<transport::FarmReference> references(owner, {id}, ids, check_reference, counts);
  measurements.expect_writers(p.roster().writers_of(transport::Role::kPlant));
  trims.expect_writers(p.roster().writers_of(transport::Role::kPlant));
  references.expect_writers(p.roster().writers_of(transport::Role::kFarmController));
  std::vector<transport::Received<transport::TurbineMeasurement>> m_scratch;
  std::vector<transport::Received<transport::TurbineTrim>> t_scratch;
  std::vector<transport::Received<transport::FarmReference>> r_scratch;
  auto drain = [&] {
    drain_into(bus, m_scratch, measurements);
    drain_into(bus, t_scratch, trims);
    drain_into(bus, r_scratch, references);
  };
  transport::FarmReference reference;
  long reference_until = 0;  // the reference in force holds before this step (hold_steps)
  long k = 0;
  auto reference_due_now = [&] { return reference_due(k, period_steps) && k >= reference_until; };
  p.run_steps(
      drain,
      [&] {
        return measurements.complete(k) && (!reference_due_now() || references.complete(k)) &&
               (k > 0 || trims.complete(0));
      },
      [&] {
        if (k == st.crash_at_step) {
          spdlog::warn("{}: fault injection: killing myself (SIGKILL) at step {}", owner, k);
          ::raise(SIGKILL);
        }
        const auto mk = measurements.take(k).front();
        if (k == 0) agent.initialise(trims.take(0).front(), mk);
        if (reference_due_now()) {
          reference = references.take(k).front();
          reference_until = k + static_cast<long>(reference.hold_steps);
          references.reject_before(reference_until, "inside the hold of the reference in force");
        }
        const auto [command, status] = agent.step(k, mk, reference);
        bus.publish(command);
        bus.publish(status);
        return ++k <= s.steps;
      },
      bystander_step_timeout(st.step_timeout), [&] { return k; },
      [&] {
        std::string what;
        if (!measurements.complete(k)) what = "TurbineMeasurement from the plant";
        if (k == 0 && !trims.complete(0))
          what += std::string(what.empty() ? "" : ", ") + "TurbineTrim from the plant";
        if (reference_due_now() && !references.complete(k))
          what += std::string(what.empty() ? "" : ", ") + "FarmReference from the farm controller";
        return owner + ": no " + what + " for step " + std::to_string(k);
      });
  transport::ParticipantReport report;
  agent.fill_report(report);
  counts.add_to(report);
  p.finish(report, s.steps, st.step_timeout);
}

}  // namespace farm::sim
