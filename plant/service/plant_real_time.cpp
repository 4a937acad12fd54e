// The real-time loops of the plant (plant/service/plant_service.h), a turbine agent
// (turbine_agent/service/agent_service.h) and the farm controller
// (farm_controller/service/farm_controller_service.h); this file holds the plant's.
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
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "plant/node/plant_node.h"
#include "plant/service/plant_service.h"
#include "scenario/farm_references.h"
#include "transport/lockstep/real_time_clock.h"
#include "transport/lockstep/step_inbox.h"
#include "transport/service/loop_support.h"
#include "turbine_agent/node/agent_node.h"

namespace farm::sim {

using transport::Topic;
using namespace transport::lockstep;
using namespace transport::service;

namespace {

// A turbine under its own controller while its agent is lost.
struct LocalControl {
  std::unique_ptr<AgentNode> controller;
  transport::FarmReference reference;  // the safe mode's
  transport::TurbineStatus last;       // of the last local step: the state a hand-back resumes
};

}  // namespace

void run_plant_real_time(Participant& p, const FarmScenario& s, const ServiceSettings& st) {
  auto& bus = p.bus();
  const auto ids = turbine_ids(s);
  const std::size_t n = ids.size();
  PlantNode plant(s);
  // What the safe mode falls back on before an agent's first status: the start references.
  const auto start_refs = start_references(s);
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
         st.start_timeout, agent_roles(ids));
  const auto start = p.wait_start(st.start_timeout);
  check_start(p, start,
              {s.steps, n, control_step_ns(s), reference_period_steps(s), /*real_time=*/true});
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
  commands.expect_writers(p.roster().writers_of(transport::Role::kAgent));
  statuses.expect_writers(p.roster().writers_of(transport::Role::kAgent));
  std::vector<transport::Received<transport::TurbineCommand>> c_scratch;
  std::vector<transport::Received<transport::TurbineStatus>> s_scratch;
  auto drain = [&] {
    c_scratch.clear();
    bus.take_received_into(c_scratch);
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
    const double p_dem = last ? last->demanded_power_w : start_refs[i].power_w;
    lc->reference = {ids[i], k, k,
                     std::clamp(std::min(p_dem, rt.safe_power_fraction * rated), 0.0, rated),
                     last ? last->thrust_limit_n : start_refs[i].thrust_limit_n};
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

}  // namespace farm::sim
