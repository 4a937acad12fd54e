// The real-time loops of the plant, a turbine agent and the farm controller (services.h).
//
// Real-time mode paces the run to the wall clock (RealTimeClock: step k begins at t_0 + k dt) and
// survives lost participants, where the lock-step mode waits for every input and fails the run:
//  * the plant is the time master. At t_k it publishes step k's measurements; each turbine's
//    command of step k must arrive by t_k+1, else the last command is held (counted late). After
//    the scenario's real_time.agent_hold_time_s without one, the turbine falls back to its own
//    local controller (the same TurbineController, run inside the plant, as a turbine's PLC does
//    when its farm link drops) in a safe mode: P_ref = min(last P_dem, safe_power_fraction
//    P_rated), the thrust limit last in force. While it is local, its measurements say so
//    (local_control) and a TurbineTrim of every step carries the local controller's state;
//  * an agent computes a command for every measurement it gets, with the references in force
//    (the latest FarmReference; transient-local, so a restarted agent has them at once). It
//    (re)starts its controller from the plant's TurbineTrim of the same step: at the start, and
//    whenever the measurement says local_control, on the farm controller's current reference
//    with u = P_ref - P_dem(trim), so that its first demand is the turbine's. The plant hands
//    the turbine back on the first command it gets for a local step, which by that rule was
//    computed from the trim of that step: bumpless, the agent continues the local controller's
//    estimator and demand;
//  * the farm controller dispatches every M steps with each turbine's latest status; a status
//    older than the dispatch's stale_after_steps makes the turbine lost (a deadline on its
//    samples), and the others take its share less what it gives in safe mode. Restarted, it
//    resumes at the current step from the statuses, without republishing the start references;
//  * the plant announces itself every second (its Announce, step k): the agents see it lost when
//    no measurement comes for the step timeout, the farm controller when no Announce does, and
//    both leave with that message. A lost agent or farm controller never stops the run: they
//    publish no Stop in this mode (an agent cut off the network must not stop the farm when its
//    link comes back); the plant and the conductor do.
#include <signal.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <thread>

#include "farmsim/lib/cosim/real_time_clock.h"
#include "farmsim/lib/cosim/service_checks.h"
#include "farmsim/lib/cosim/services.h"
#include "farmsim/lib/nodes/agent_node.h"
#include "farmsim/lib/nodes/farm_controller_node.h"
#include "farmsim/lib/nodes/plant_node.h"
#include "transport/lockstep/step_inbox.h"

namespace farm::sim {

using transport::Topic;
using namespace transport::lockstep;
using Steady = std::chrono::steady_clock;

namespace {

constexpr long kHeartbeatEverySteps = 20;  // the plant's Announce: every second at 0.05 s

// Waits for t through the bus, taking what arrives (a bus with samples pending does not block),
// so that a Stop or a signal still ends the wait at once.
void sleep_until(Participant& p, const std::function<void()>& drain, Steady::time_point t,
                 long step) {
  p.wait_until_deadline(
      drain, [] { return false; }, t, step);
}

// The newest valid sample per expected turbine (farm order), whatever its step. Older or equal
// steps than the one held are superseded (counted late); invalid ones and unknown turbines are
// rejected and counted as everywhere; known turbines not expected here are another's.
template <class T>
class Latest {
 public:
  Latest(std::vector<std::uint16_t> ids, std::vector<std::uint16_t> known, Validator<T> validator,
         RejectionCounts& counts, std::uint32_t& late, std::string owner)
      : ids_(std::move(ids)),
        known_(std::move(known)),
        validator_(std::move(validator)),
        counts_(counts),
        late_(late),
        owner_(std::move(owner)),
        latest_(ids_.size()) {}
  void offer_all(const std::vector<T>& samples) {
    for (const auto& s : samples) offer(s);
  }
  void offer(const T& s) {
    const auto it = std::find(ids_.begin(), ids_.end(), s.turbine_id);
    if (it == ids_.end()) {
      if (std::find(known_.begin(), known_.end(), s.turbine_id) != known_.end()) return;
      counts_.count(Rejection::kUnknownTurbine);
      spdlog::warn("{}: rejected {} for unknown turbine {}", owner_,
                   transport::topic_name(transport::topic_of<T>), s.turbine_id);
      return;
    }
    if (validator_) {
      if (auto bad = validator_(s)) {
        counts_.count(bad->first);
        spdlog::warn("{}: rejected {} for turbine {} at step {}: {}", owner_,
                     transport::topic_name(transport::topic_of<T>), s.turbine_id, s.step,
                     bad->second);
        return;
      }
    }
    auto& slot = latest_[static_cast<std::size_t>(it - ids_.begin())];
    if (slot && slot->step >= s.step) {
      ++late_;
      return;
    }
    slot = s;
  }
  const std::vector<std::optional<T>>& all() const { return latest_; }
  const std::optional<T>& at(std::size_t i) const { return latest_[i]; }

 private:
  std::vector<std::uint16_t> ids_;
  std::vector<std::uint16_t> known_;
  Validator<T> validator_;
  RejectionCounts& counts_;
  std::uint32_t& late_;
  std::string owner_;
  std::vector<std::optional<T>> latest_;
};

template <class T>
void drain_latest(transport::Bus& bus, std::vector<T>& scratch, Latest<T>& latest) {
  scratch.clear();
  bus.take_into(scratch);
  latest.offer_all(scratch);
}

std::string seconds(std::chrono::nanoseconds d) {
  return std::to_string(std::chrono::duration<double>(d).count()) + " s";
}

// A turbine under its own controller while its agent is lost.
struct LocalControl {
  std::unique_ptr<AgentNode> controller;
  transport::FarmReference reference;  // the safe mode's
  transport::TurbineStatus last;       // of the last local step: the state a hand-back resumes
};

}  // namespace

// ---- plant ------------------------------------------------------------------------------------

void run_plant_real_time(Participant& p, const FarmScenario& s, const ServiceSettings& st) {
  auto& bus = p.bus();
  const auto ids = turbine_ids(s);
  const std::size_t n = ids.size();
  PlantNode plant(s);
  const FarmControllerNode reference_schedule(s);
  // What the safe mode falls back on before an agent's first status: the start references.
  const auto start_references = reference_schedule.initial_references();
  bus.subscribe(Topic::kTurbineCommand);
  bus.subscribe(Topic::kTurbineStatus);  // the safe mode's last P_dem and thrust limit
  bus.advertise(Topic::kTurbineMeasurement);
  bus.advertise(Topic::kPlantTruth);
  bus.advertise(Topic::kTurbineTrim);
  // Per turbine's writer when routed (transport/bus.h): its agent and the recorder.
  const bool routed = !bus.options().turbines.empty();
  p.join({{Topic::kTurbineCommand, true, n},
          {Topic::kTurbineStatus, true, n},
          {Topic::kTurbineMeasurement, false, routed ? 2 : n + 1},
          {Topic::kPlantTruth, false, 1},
          {Topic::kTurbineTrim, false, routed ? 1 : n}},
         st.start_timeout);
  const auto start = p.wait_start(st.start_timeout);
  check_start(p, start, s, reference_schedule.reference_period_steps(), true);
  const RealTimeClock clock(start);
  const auto& rt = s.real_time;
  const long hold_steps = std::max(1L, std::lround(rt.agent_hold_time_s / s.control_step_s));

  RejectionCounts counts;
  std::uint32_t late = 0, safe_entries = 0, retakes = 0;
  StepInbox<transport::TurbineCommand> commands("plant", ids, ids, check_command, counts);
  commands.count_past_as_late(&late);
  std::uint32_t superseded_statuses = 0;  // not inputs of a step: not counted as late
  Latest<transport::TurbineStatus> statuses(ids, ids, check_status, counts, superseded_statuses,
                                            "plant");
  std::vector<transport::TurbineCommand> c_scratch;
  std::vector<transport::TurbineStatus> s_scratch;
  auto drain = [&] {
    c_scratch.clear();
    bus.take_into(c_scratch);
    commands.offer_all(c_scratch);
    drain_latest(bus, s_scratch, statuses);
  };

  std::vector<transport::TurbineMeasurement> m;
  std::vector<transport::PlantTruth> truth;
  plant.outputs(0, m, truth);
  // The command in force per turbine, held while its agent is late: at first the trim's.
  std::vector<transport::TurbineCommand> applied(n);
  for (std::size_t i = 0; i < n; ++i)
    applied[i] = {ids[i], 0, m[i].pitch_rad, m[i].generator_torque_n_m};
  std::vector<long> last_command_step(n, 0);
  std::vector<std::unique_ptr<LocalControl>> local(n);
  // Until its agent's first command, a turbine's trim goes out with every measurement, so that an
  // agent that missed step 0 (slow to start, or started late) starts from the step it sees.
  std::vector<bool> awaiting(n, true);
  auto publish_step = [&](long k) {
    for (std::size_t i = 0; i < n; ++i) {
      m[i].local_control = local[i] != nullptr;
      if (local[i]) {
        bus.publish(transport::TurbineTrim{ids[i], k, local[i]->last.wind_estimate_m_s,
                                           local[i]->last.u_w, local[i]->last.demanded_power_w});
      } else if (awaiting[i]) {
        auto trim = plant.trims()[i];
        trim.step = k;
        bus.publish(trim);
      }
      bus.publish(m[i]);
      bus.publish(truth[i]);
    }
  };

  auto enter_local = [&](std::size_t i, long k) {
    auto lc = std::make_unique<LocalControl>();
    lc->controller = std::make_unique<AgentNode>(s, ids[i]);
    // Its estimator starts at the wind the turbine sees; u = 0 with P_ref = the last P_dem keeps
    // the demand where the agent left it.
    lc->controller->initialise({ids[i], k, truth[i].wind_m_s, 0.0}, m[i]);
    const double rated = s.farm.turbines[i].type->dynamics->generator.rated_power_w;
    const auto& last = statuses.at(i);
    const double p_dem = last ? last->demanded_power_w : start_references[i].power_reference_w;
    lc->reference = {ids[i], k, k,
                     std::clamp(std::min(p_dem, rt.safe_power_fraction * rated), 0.0, rated),
                     last ? last->thrust_limit_n : start_references[i].thrust_limit_n};
    spdlog::warn(
        "plant: turbine {}: no command for {} steps: local safe mode at step {} (t = {} s), "
        "P_ref {:.3f} MW, thrust limit {:.1f} kN",
        ids[i], k - last_command_step[i], k, static_cast<double>(k) * s.control_step_s,
        lc->reference.power_reference_w / 1e6, lc->reference.thrust_limit_n / 1e3);
    local[i] = std::move(lc);
    ++safe_entries;
  };

  sleep_until(p, drain, clock.step_begin(0), 0);
  publish_step(0);
  for (long k = 0; k < s.steps; ++k) {
    p.wait_until_deadline(
        drain, [&] { return commands.complete(k); }, clock.step_begin(k + 1), k);
    const auto got = commands.take_available(k);
    for (std::size_t i = 0; i < n; ++i) {
      if (local[i]) {
        if (got[i]) {  // computed from this step's trim: the agent takes the turbine back
          spdlog::info("plant: turbine {}: agent back in control at step {} (t = {} s)", ids[i], k,
                       static_cast<double>(k) * s.control_step_s);
          local[i].reset();
          awaiting[i] = false;
          ++retakes;
          applied[i] = *got[i];
          last_command_step[i] = k;
        } else {
          auto [cmd, status] = local[i]->controller->step(k, m[i], local[i]->reference);
          applied[i] = cmd;
          local[i]->last = status;
        }
      } else if (got[i]) {
        applied[i] = *got[i];
        last_command_step[i] = k;
        awaiting[i] = false;
      } else {
        ++late;
        if (k - last_command_step[i] >= hold_steps) {
          enter_local(i, k);
          auto [cmd, status] = local[i]->controller->step(k, m[i], local[i]->reference);
          applied[i] = cmd;
          local[i]->last = status;
        }
      }
    }
    plant.advance(k, applied);
    plant.outputs(k + 1, m, truth);
    sleep_until(p, drain, clock.step_begin(k + 1), k);
    publish_step(k + 1);
    if ((k + 1) % kHeartbeatEverySteps == 0) p.announce(transport::ParticipantState::kReady, k + 1);
  }
  transport::ParticipantReport report;
  plant.fill_report(report);
  counts.add_to(report);
  report.late_inputs = late;
  report.safe_mode_entries = safe_entries;
  report.retakes = retakes;
  spdlog::info("plant: real-time run done: {} late commands, {} safe-mode entries, {} hand-backs",
               late, safe_entries, retakes);
  p.finish(report, s.steps, st.step_timeout);
}

// ---- turbine agent ----------------------------------------------------------------------------

void run_agent_real_time(Participant& p, const FarmScenario& s, const ServiceSettings& st) {
  auto& bus = p.bus();
  const auto ids = turbine_ids(s);
  const std::uint16_t id = p.identity().turbine_id;
  const std::string owner = p.identity().name;
  const long period_steps = FarmControllerNode(s).reference_period_steps();
  const RealTimeClock clock(join_agent(p, s, st, period_steps));

  RejectionCounts counts;
  std::uint32_t late = 0, mode_switches = 0, controller_rejections = 0;
  Latest<transport::TurbineMeasurement> measurement({id}, ids, check_measurement, counts, late,
                                                    owner);
  std::vector<transport::TurbineMeasurement> m_scratch;
  std::vector<transport::TurbineTrim> t_scratch;
  std::vector<transport::FarmReference> r_scratch;
  std::map<std::int64_t, transport::TurbineTrim> trims;         // by step, own turbine
  std::map<std::int64_t, transport::FarmReference> references;  // by effective step
  auto drain = [&] {
    drain_latest(bus, m_scratch, measurement);
    t_scratch.clear();
    bus.take_into(t_scratch);
    for (const auto& t : t_scratch)
      if (t.turbine_id == id) trims[t.step] = t;
    r_scratch.clear();
    bus.take_into(r_scratch);
    for (const auto& r : r_scratch) {
      if (r.turbine_id != id) continue;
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

// ---- farm controller --------------------------------------------------------------------------

void run_farm_controller_real_time(Participant& p, const FarmScenario& s,
                                   const ServiceSettings& st) {
  auto& bus = p.bus();
  const auto ids = turbine_ids(s);
  FarmControllerNode fc(s, true);
  bus.subscribe(Topic::kAnnounce);  // the plant's heartbeat
  const RealTimeClock clock(join_farm_controller(p, s, st, fc));

  RejectionCounts counts;
  std::uint32_t late = 0;
  Latest<transport::TurbineStatus> statuses(ids, ids, check_status, counts, late,
                                            "farm controller");
  std::vector<transport::TurbineStatus> s_scratch;
  std::vector<transport::Announce> a_scratch;
  std::int64_t plant_step = -1;
  auto plant_seen = Steady::now();
  auto drain = [&] {
    drain_latest(bus, s_scratch, statuses);
    a_scratch.clear();
    bus.take_into(a_scratch);
    for (const auto& a : a_scratch) {
      if (a.role != transport::Role::kPlant || a.run_id != p.identity().run_id) continue;
      if (a.step > plant_step) {
        plant_step = a.step;
        plant_seen = Steady::now();
      }
    }
  };
  auto plant_alive = [&](long k) {
    if (Steady::now() - plant_seen <= st.step_timeout) return;
    const std::string why = "farm controller: plant lost: no sign of it for " +
                            seconds(st.step_timeout) + " (last at step " +
                            std::to_string(plant_step) + ")";
    p.announce(transport::ParticipantState::kFailed, k);
    throw RunAborted(transport::StopReason::kTimeout, why, k);
  };

  const long period = fc.reference_period_steps();
  const long now_step = std::max(0L, clock.current_step());
  const bool restarted = clock.current_step() > 0;
  if (!restarted) {
    for (const auto& r : fc.initial_references()) bus.publish(r);
  }
  long k = 0;
  if (fc.dispatches()) {
    // The first dispatch waits for a status of every turbine (at most the dispatch's lost
    // window): one not heard of yet would count as lost and be sent nothing. Restarted, the
    // agents kept their references meanwhile; it resumes from what they report.
    const long window = s.farm_controller->dispatch.stale_after_steps;
    p.wait_until_deadline(
        drain,
        [&] {
          for (const auto& x : statuses.all())
            if (!x) return false;
          return true;
        },
        clock.step_begin(now_step + window), now_step);
    const long at = std::max(0L, clock.current_step());
    k = at == 0 ? 0 : (at / period + 1) * period;
    if (restarted)
      spdlog::info(
          "farm controller: joined a running real-time run at step {}; resuming at "
          "step {} from the agents' statuses",
          now_step, k);
    if (k > 0) sleep_until(p, drain, clock.step_begin(k), k);
  }
  for (; k <= s.steps; k += period) {
    // Step k's statuses come just after t_k; those missing by t_k+1 are taken at their latest.
    p.wait_until_deadline(
        drain,
        [&] {
          for (const auto& x : statuses.all())
            if (!x || x->step < k) return false;
          return true;
        },
        clock.step_begin(k + 1), k);
    plant_alive(k);
    for (const auto& x : statuses.all()) late += !x || x->step < k;
    const auto out = fc.step_latest(k, statuses.all());
    if (out.status) bus.publish(*out.status);
    if (k < s.steps)
      for (const auto& r : out.references) bus.publish(r);
    if (k + period <= s.steps) sleep_until(p, drain, clock.step_begin(k + period), k);
  }
  transport::ParticipantReport report;
  counts.add_to(report);
  report.late_inputs = late;
  p.finish(report, s.steps, st.step_timeout);
}

}  // namespace farm::sim
