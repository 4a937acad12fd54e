#include "farmsim/lib/cosim/services.h"

#include "farmsim/lib/cosim/plant_records.h"
#include "farmsim/lib/cosim/service_checks.h"
#include "farmsim/lib/cosim/status_records.h"

#include <signal.h>
#include <spdlog/spdlog.h>
#include <xxhash.h>

#include <string>

#include "farmsim/lib/nodes/agent_node.h"
#include "farmsim/lib/nodes/farm_controller_node.h"
#include "farmsim/lib/nodes/plant_node.h"
#include "transport/lockstep/step_inbox.h"

namespace farm::sim {

using transport::Topic;
using namespace transport::lockstep;

std::uint64_t scenario_hash(const FarmScenario& s) {
  return XXH3_64bits(s.text.data(), s.text.size());
}

std::vector<std::uint16_t> turbine_ids(const FarmScenario& s) {
  std::vector<std::uint16_t> ids;
  for (const auto& t : s.farm.turbines) ids.push_back(static_cast<std::uint16_t>(t.id));
  return ids;
}

std::string id_list(const std::vector<std::uint16_t>& ids) {
  std::string out;
  for (std::size_t i = 0; i < ids.size() && i < 8; ++i)
    out += (i ? ", " : "") + std::to_string(ids[i]);
  if (ids.size() > 8) out += " and " + std::to_string(ids.size() - 8) + " more";
  return out;
}

void check_start(Participant& p, const transport::Start& start, const FarmScenario& s,
                 long period_steps, bool real_time) {
  const auto dt_ns = static_cast<std::int64_t>(std::llround(s.control_step_s * 1e9));
  std::string bad;
  if (start.step != 0) bad = "starts at step " + std::to_string(start.step) + ", not 0";
  if (start.n_steps != s.steps)
    bad =
        "has " + std::to_string(start.n_steps) + " steps, the scenario " + std::to_string(s.steps);
  if (start.n_turbines != s.farm.turbines.size())
    bad = "has " + std::to_string(start.n_turbines) + " turbines, the scenario " +
          std::to_string(s.farm.turbines.size());
  if (start.dt_ns != dt_ns) bad = "has dt " + std::to_string(start.dt_ns) + " ns";
  if (start.reference_period_steps != period_steps)
    bad = "has reference period " + std::to_string(start.reference_period_steps) + " steps";
  if (start.real_time != real_time)
    bad = std::string("is ") + (start.real_time ? "real-time" : "lock-step") + ", this process " +
          (real_time ? "real-time" : "lock-step") + " (--real-time on every process or none)";
  if (!bad.empty()) {
    const std::string why = p.identity().name + ": the conductor's Start " + bad;
    p.fail(transport::StopReason::kFailed, why, 0);
    throw RunAborted(transport::StopReason::kFailed, why, 0);
  }
}

transport::Start join_agent(Participant& p, const FarmScenario& s, const ServiceSettings& st,
                            long period_steps) {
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
         st.start_timeout);
  const auto start = p.wait_start(st.start_timeout);
  check_start(p, start, s, period_steps, st.real_time);
  return start;
}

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
  p.join(needs, st.start_timeout);
  const auto start = p.wait_start(st.start_timeout);
  check_start(p, start, s, fc.reference_period_steps(), st.real_time);
  return start;
}

namespace {

template <class T>
void drain_into(transport::Bus& bus, std::vector<T>& scratch, StepInbox<T>& inbox) {
  scratch.clear();
  bus.take_into(scratch);
  inbox.offer_all(scratch);
}

}  // namespace

// ---- plant ------------------------------------------------------------------------------------

void run_plant_service(Participant& p, const FarmScenario& s, const ServiceSettings& st) {
  if (st.real_time) return run_plant_real_time(p, s, st);
  auto& bus = p.bus();
  const auto ids = turbine_ids(s);
  const std::size_t n = ids.size();
  // The trim (the farm's steady start) comes first, so that the run's deadlines never include it.
  PlantNode plant(s);
  FarmControllerNode reference_schedule(s);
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
         st.start_timeout);
  const auto start = p.wait_start(st.start_timeout);
  check_start(p, start, s, reference_schedule.reference_period_steps(), false);

  RejectionCounts counts;
  StepInbox<transport::TurbineCommand> commands("plant", ids, ids, check_command, counts);
  std::vector<transport::TurbineCommand> scratch;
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

// ---- turbine agent ----------------------------------------------------------------------------

void run_agent_service(Participant& p, const FarmScenario& s, const ServiceSettings& st) {
  if (st.real_time) return run_agent_real_time(p, s, st);
  auto& bus = p.bus();
  const auto ids = turbine_ids(s);
  const std::uint16_t id = p.identity().turbine_id;
  AgentNode agent(s, id);
  const long period_steps = FarmControllerNode(s).reference_period_steps();
  join_agent(p, s, st, period_steps);

  RejectionCounts counts;
  const std::string owner = p.identity().name;
  StepInbox<transport::TurbineMeasurement> measurements(owner, {id}, ids, check_measurement,
                                                        counts);
  StepInbox<transport::TurbineTrim> trims(owner, {id}, ids, {}, counts);
  StepInbox<transport::FarmReference> references(owner, {id}, ids, check_reference, counts);
  std::vector<transport::TurbineMeasurement> m_scratch;
  std::vector<transport::TurbineTrim> t_scratch;
  std::vector<transport::FarmReference> r_scratch;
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

// ---- farm controller --------------------------------------------------------------------------

void run_farm_controller_service(Participant& p, const FarmScenario& s, const ServiceSettings& st) {
  if (st.real_time) return run_farm_controller_real_time(p, s, st);
  auto& bus = p.bus();
  const auto ids = turbine_ids(s);
  FarmControllerNode fc(s);
  join_farm_controller(p, s, st, fc);

  RejectionCounts counts;
  StepInbox<transport::TurbineStatus> statuses("farm controller", ids, ids, check_status, counts);
  std::vector<transport::TurbineStatus> scratch;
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
