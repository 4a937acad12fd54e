// The farm controller's real-time loop (plant/service/plant_real_time.cpp describes the mode).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "farm_controller/service/farm_controller_service.h"
#include "scenario/farm_references.h"
#include "transport/lockstep/real_time_clock.h"
#include "transport/lockstep/step_inbox.h"
#include "transport/service/loop_support.h"

namespace farm::sim {

using transport::Topic;
using namespace transport::lockstep;
using namespace transport::service;

void run_farm_controller_real_time(Participant& p, const FarmScenario& s,
                                   const ServiceSettings& st) {
  auto& bus = p.bus();
  const auto ids = turbine_ids(s);
  FarmControllerNode fc(s, true);
  const RealTimeClock clock(join_farm_controller(p, s, st, fc));

  RejectionCounts counts;
  std::uint32_t late = 0;
  Latest<transport::TurbineStatus> statuses(ids, ids, check_status, counts, late,
                                            "farm controller");
  statuses.expect_writers(p.roster().writers_of(transport::Role::kAgent));
  std::vector<transport::Received<transport::TurbineStatus>> s_scratch;
  std::int64_t plant_step = -1;
  auto plant_seen = Steady::now();
  auto drain = [&] {
    drain_latest(bus, s_scratch, statuses);
    // The roster's: a plant's heartbeat from the participant that holds the plant's role.
    for (const auto& a : p.take_announces()) {
      if (a.role != transport::Role::kPlant) continue;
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
