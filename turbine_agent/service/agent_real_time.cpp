// A turbine agent's real-time loop (plant/service/plant_real_time.cpp describes the mode).
#include <signal.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scenario/farm_references.h"
#include "transport/lockstep/real_time_clock.h"
#include "transport/lockstep/step_inbox.h"
#include "transport/service/loop_support.h"
#include "turbine_agent/node/agent_node.h"
#include "turbine_agent/service/agent_service.h"

namespace farm::sim {

using transport::Topic;
using namespace transport::lockstep;
using namespace transport::service;

void run_agent_real_time(Participant& p, const FarmScenario& s, const ServiceSettings& st) {
  auto& bus = p.bus();
  const auto ids = turbine_ids(s);
  const std::uint16_t id = p.identity().turbine_id;
  const std::string owner = p.identity().name;
  const long period_steps = reference_period_steps(s);
  const RealTimeClock clock(join_agent(p, s, st));

  RejectionCounts counts;
  std::uint32_t late = 0, mode_switches = 0, controller_rejections = 0;
  Latest<transport::TurbineMeasurement> measurement({id}, ids, check_measurement, counts, late,
                                                    owner);
  const WriterCheck from_plant = p.roster().writers_of(transport::Role::kPlant);
  const WriterCheck from_farm_controller = p.roster().writers_of(transport::Role::kFarmController);
  measurement.expect_writers(from_plant);
  std::vector<transport::Received<transport::TurbineMeasurement>> m_scratch;
  std::vector<transport::Received<transport::TurbineTrim>> t_scratch;
  std::vector<transport::Received<transport::FarmReference>> r_scratch;
  std::map<std::int64_t, transport::TurbineTrim> trims;         // by step, own turbine
  std::map<std::int64_t, transport::FarmReference> references;  // by effective step
  auto drain = [&] {
    drain_latest(bus, m_scratch, measurement);
    t_scratch.clear();
    bus.take_received_into(t_scratch);
    for (const auto& [writer, t] : t_scratch)
      if (t.turbine_id == id && writer_allowed(from_plant, t, writer, counts, owner))
        trims[t.step] = t;
    r_scratch.clear();
    bus.take_received_into(r_scratch);
    for (const auto& [writer, r] : r_scratch) {
      if (r.turbine_id != id) continue;
      if (!writer_allowed(from_farm_controller, r, writer, counts, owner)) continue;
      if (auto bad = check_reference(r)) {
        counts.count(bad->first);
        spdlog::warn("{}: rejected FarmReference at step {}: {}", owner, r.step, bad->second);
        continue;
      }
      references[r.effective_step] = r;
    }
  };

  // The reference in force at k: the latest effective at or before k (the earliest, for an agent
  // that joined after it was issued for a later step); older ones are dropped.
  auto reference_at = [&](long k) -> std::optional<transport::FarmReference> {
    if (references.empty()) return std::nullopt;
    auto ref = references.upper_bound(k);
    if (ref != references.begin()) {
      --ref;
      references.erase(references.begin(), ref);
    }
    return ref->second;
  };
  std::unique_ptr<AgentNode> agent;
  auto retire = [&] {
    if (!agent) return;
    transport::ParticipantReport r;
    agent->fill_report(r);
    mode_switches += r.mode_switches;
    controller_rejections += r.controller_rejections;
    agent.reset();
  };
  long done = -1;
  long retake_from = -1;  // the step the agent first saw it has to take the turbine over
  for (;;) {
    if (done + 1 == st.crash_at_step) {
      spdlog::warn("{}: fault injection: killing myself (SIGKILL) at step {}", owner, done + 1);
      ::raise(SIGKILL);
    }
    const auto plant_deadline = Steady::now() + st.step_timeout;
    const bool got = p.wait_until_deadline(
        drain, [&] { return measurement.at(0) && measurement.at(0)->step > done; }, plant_deadline,
        done);
    if (!got) {
      const std::string why = owner + ": plant lost: no TurbineMeasurement for " +
                              seconds(st.step_timeout) + " after step " + std::to_string(done);
      p.announce(transport::ParticipantState::kFailed, done);
      throw RunAborted(transport::StopReason::kTimeout, why, done);
    }
    const auto mk = *measurement.at(0);
    const long k = static_cast<long>(mk.step);
    if (done >= 0 && k > done + 1) late += static_cast<std::uint32_t>(k - done - 1);
    done = k;
    if (mk.local_control || !agent) {
      // (Re)start from the plant's trim of this very step; it comes with the measurement, so
      // wait for it no longer than the step lasts.
      p.wait_until_deadline(
          drain, [&] { return trims.count(k) > 0; }, clock.step_begin(k + 1), k);
      const auto trim = trims.find(k);
      if (trim == trims.end()) {
        ++late;
        continue;
      }
      // Take over on the farm controller's current reference, not one from before the agent
      // was cut off (its u would be computed for a reference about to change): one issued in
      // the last two dispatch periods. A farm controller that is itself away does not keep
      // the turbine local for ever: after three periods the latest reference is taken.
      if (retake_from < 0) retake_from = k;
      const auto in_force = reference_at(k);
      const bool current = in_force && in_force->step >= k - 2 * period_steps;
      if (!current && k < retake_from + 3 * period_steps && k > 0) {
        ++late;
        continue;
      }
      retake_from = -1;
      const bool retake = agent != nullptr || k > 0;
      retire();
      agent = std::make_unique<AgentNode>(s, id);
      // Bumpless: the agent comes back on its own power reference (the farm controller's, held
      // at a limit typically above what the turbine gives: P_dem = P_ref - u); starting at the
      // trim's u it would demand another power at once. It starts at u = P_ref - P_dem(trim),
      // so its first demand is the one the turbine runs at (u >= 0: a reference below that is
      // followed down, which only lowers the thrust).
      auto start = trim->second;
      if (const auto in_force = reference_at(k)) {
        start.u_w = std::max(0.0, in_force->power_reference_w - start.demanded_power_w);
      }
      agent->initialise(start, mk);
      if (retake)
        spdlog::info("{}: taking the turbine back from its local controller at step {} (t = {} s)",
                     owner, k, static_cast<double>(k) * s.control_step_s);
    }
    trims.erase(trims.begin(), trims.upper_bound(k));
    const auto reference = reference_at(k);
    if (!reference) {
      spdlog::warn("{}: no FarmReference yet at step {}; the step is skipped", owner, k);
      ++late;
      continue;
    }
    const auto [command, status] = agent->step(k, mk, *reference);
    bus.publish(command);
    bus.publish(status);
    if (k >= s.steps) break;
  }
  retire();
  transport::ParticipantReport report;
  counts.add_to(report);
  report.mode_switches = mode_switches;
  report.controller_rejections = controller_rejections;
  report.late_inputs = late;
  p.finish(report, s.steps, st.step_timeout);
}

}  // namespace farm::sim
