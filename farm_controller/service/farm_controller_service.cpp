// The farm controller's lock-step loop and the join both modes share.
#include "farm_controller/service/farm_controller_service.h"

#include <algorithm>
#include <string>
#include <vector>

#include "scenario/farm_references.h"
#include "transport/lockstep/status_records.h"
#include "transport/lockstep/step_inbox.h"
#include "transport/service/loop_support.h"

namespace farm::sim {

using transport::Topic;
using namespace transport::lockstep;
using namespace transport::service;

transport::Start join_farm_controller(Participant& p, const FarmScenario& s,
                                      const ServiceSettings& st, const FarmControllerNode& fc) {
  auto& bus = p.bus();
  const std::size_t n = s.farm.turbines.size();
  bus.subscribe(Topic::kTurbineStatus);
  bus.advertise(Topic::kFarmReference);
  // With per-turbine routing, per turbine's writer: its agent (see the plant).
  const bool routed = !bus.options().turbines.empty();
  std::vector<MatchNeed> needs = {{Topic::kTurbineStatus, true, n},
                                  {Topic::kFarmReference, false, routed ? 1 : n}};
  if (!st.real_time) {  // the recorder's statuses (real time: it reads them itself)
    bus.advertise(Topic::kStatusRecord);
    needs.push_back({Topic::kStatusRecord, false, 1});
  }
  if (fc.dispatches()) {
    bus.advertise(Topic::kFarmStatus);
    needs.push_back({Topic::kFarmStatus, false, 1});
  }
  std::vector<RoleNeed> roles = agent_roles(turbine_ids(s));
  if (st.real_time) roles.push_back({transport::Role::kPlant, 0});  // its heartbeat
  p.join(needs, st.start_timeout, roles);
  const auto start = p.wait_start(st.start_timeout);
  check_start(p, start,
              {s.steps, s.farm.turbines.size(), control_step_ns(s), fc.reference_period_steps(),
               st.real_time});
  return start;
}

void run_farm_controller_service(Participant& p, const FarmScenario& s, const ServiceSettings& st) {
  if (st.real_time) return run_farm_controller_real_time(p, s, st);
  auto& bus = p.bus();
  const auto ids = turbine_ids(s);
  FarmControllerNode fc(s);
  join_farm_controller(p, s, st, fc);

  RejectionCounts counts;
  StepInbox<transport::TurbineStatus> statuses("farm controller", ids, ids, check_status, counts);
  statuses.expect_writers(p.roster().writers_of(transport::Role::kAgent));
  std::vector<transport::Received<transport::TurbineStatus>> scratch;
  std::vector<transport::StatusRecord> records;
  // Relaying the scenario's references, the farm controller knows them ahead of time: it sends
  // them at least kRelayLeadSteps early, so that no agent waits for them (the round trip agent
  // -> farm controller -> agent leaves each step's critical path; what the agents compute is the
  // same), and each one holds for as long as the scenario's signals keep its values
  // (FarmReference::hold_steps, at most kRelayMaxHoldSteps): a constant reference costs a sample
  // per turbine every kRelayMaxHoldSteps steps, not one every step. Signals that change every
  // step go kRelayBatchSteps steps at a time, turbine by turbine: over Cyclone a turbine's batch
  // is one datagram (Bus::publish_all).
  // Dispatched references depend on the dispatch step's statuses: they cannot be early.
  std::vector<long> next_effective(ids.size(), 1);  // turbine i's first reference not yet sent
  std::vector<transport::FarmReference> relay_batch;
  auto relay_ahead = [&](long k) {  // at step k
    relay_batch.clear();
    const long horizon = std::min<long>(k + kRelayLeadSteps + kRelayBatchSteps, s.steps);
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (next_effective[i] > k + kRelayLeadSteps + 1) continue;
      while (next_effective[i] <= horizon) {
        relay_batch.push_back(
            fc.relayed_reference(i, next_effective[i], kRelayMaxHoldSteps, s.steps));
        relay_batch.back().step = k;  // issued now
        next_effective[i] += relay_batch.back().hold_steps;
      }
    }
    if (!relay_batch.empty()) bus.publish_all(relay_batch);  // turbine by turbine
  };
  for (const auto& r : fc.initial_references()) bus.publish(r);
  if (!fc.dispatches()) relay_ahead(0);
  // Every step: the farm controller forwards the step's statuses to the recorder (StatusRecord),
  // and at its own steps (fc.steps_at) it relays or dispatches first.
  long k = 0;
  p.run_steps([&] { drain_into(bus, scratch, statuses); }, [&] { return statuses.complete(k); },
              [&] {
                const auto taken = statuses.take(k);
                if (fc.steps_at(k)) {
                  if (!fc.dispatches()) {
                    relay_ahead(k);
                  } else {
                    const auto out = fc.step(k, taken);
                    if (out.status) bus.publish(*out.status);
                    if (k < s.steps)
                      for (const auto& r : out.references) bus.publish(r);
                  }
                }
                // After the references: they are the agents' critical path, the records are not.
                pack_status_records(k, taken, records);
                bus.publish_all(records);
                return ++k <= s.steps;
              },
              st.step_timeout, [&] { return k; },
              [&] {
                return "farm controller: no TurbineStatus from turbine " +
                       id_list(statuses.missing(k)) + " for step " + std::to_string(k);
              });
  transport::ParticipantReport report;
  counts.add_to(report);
  p.finish(report, s.steps, st.step_timeout);
}

}  // namespace farm::sim
