// The recorder and conductor of a lock-step run (services.h).
#include <spdlog/spdlog.h>

#include <cmath>
#include <map>
#include <optional>
#include <set>

#include "farmsim/lib/cosim/services.h"
#include "farmsim/lib/nodes/farm_controller_node.h"
#include "farmsim/lib/nodes/recorder.h"
#include "transport/lockstep/step_inbox.h"

namespace farm::sim {

using transport::Role;
using transport::Topic;
using namespace transport::lockstep;

namespace {

struct RosterEntry {
  Role role;
  std::uint16_t turbine_id;
  std::string name;
  std::optional<transport::Announce> announce;  // the latest
  std::optional<transport::ParticipantReport> report;
};

std::string participant_name(Role role, std::uint16_t turbine_id) {
  if (role == Role::kAgent) return "agent of turbine " + std::to_string(turbine_id);
  return std::string(role_name(role));
}

}  // namespace

RecordedRun run_recorder_service(Participant& p, const FarmScenario& s, const ServiceSettings& st,
                                 const std::function<void(long, long)>& progress) {
  RecordedRun run;
  auto& bus = p.bus();
  const auto ids = turbine_ids(s);
  const std::size_t n = ids.size();
  const std::uint64_t hash = scenario_hash(s);
  const FarmControllerNode schedule(s);
  Recorder recorder(s);

  std::vector<RosterEntry> roster;
  roster.push_back({Role::kPlant, 0, "plant", {}, {}});
  for (auto id : ids)
    roster.push_back({Role::kAgent, id, participant_name(Role::kAgent, id), {}, {}});
  roster.push_back({Role::kFarmController, 0, "farm controller", {}, {}});
  std::map<std::uint32_t, transport::Announce> observers;  // by pid

  bus.subscribe(Topic::kAnnounce);
  bus.subscribe(Topic::kParticipantReport);
  bus.subscribe(Topic::kTurbineMeasurement);
  bus.subscribe(Topic::kPlantTruth);
  bus.subscribe(Topic::kTurbineCommand);
  bus.subscribe(Topic::kTurbineStatus);
  std::vector<MatchNeed> needs = {{Topic::kTurbineMeasurement, true, 1},
                                  {Topic::kPlantTruth, true, 1},
                                  {Topic::kTurbineCommand, true, n},
                                  {Topic::kTurbineStatus, true, n}};
  if (schedule.dispatches()) {
    bus.subscribe(Topic::kFarmStatus);
    needs.push_back({Topic::kFarmStatus, true, 1});
  }
  bus.advertise(Topic::kStart);

  std::vector<transport::Announce> announces;
  std::vector<transport::ParticipantReport> reports;
  auto drain_control = [&] {
    announces.clear();
    bus.take_into(announces);
    for (const auto& a : announces) {
      if (a.role == Role::kObserver) {
        observers[a.pid] = a;
        continue;
      }
      if (a.run_id != p.identity().run_id) continue;
      for (auto& e : roster) {
        if (e.role != a.role || e.turbine_id != a.turbine_id) continue;
        if (a.protocol_version != kProtocolVersion) {
          throw RunAborted(transport::StopReason::kFailed,
                           e.name + " speaks lock-step protocol " +
                               std::to_string(a.protocol_version) + ", the recorder " +
                               std::to_string(kProtocolVersion),
                           0);
        }
        if (a.scenario_hash != hash) {
          throw RunAborted(
              transport::StopReason::kFailed,
              e.name + " (pid " + std::to_string(a.pid) +
                  ") loaded another scenario than the recorder (scenario hash differs)",
              0);
        }
        if (a.state == transport::ParticipantState::kFailed) {
          throw RunAborted(transport::StopReason::kFailed, e.name + " failed", a.step);
        }
        e.announce = a;
      }
    }
    reports.clear();
    bus.take_into(reports);
    for (const auto& r : reports) {
      if (r.run_id != p.identity().run_id) continue;
      for (auto& e : roster)
        if (e.role == r.role && e.turbine_id == r.turbine_id) e.report = r;
    }
  };
  auto record_processes = [&] {
    run.processes.clear();
    run.processes.push_back({Role::kRecorder, 0, std::string(to_string(bus.options().vendor)),
                             static_cast<std::uint32_t>(::getpid())});
    for (const auto& e : roster)
      if (e.announce)
        run.processes.push_back({e.role, e.turbine_id, e.announce->vendor, e.announce->pid});
    for (const auto& [pid, a] : observers)
      run.processes.push_back({Role::kObserver, 0, a.vendor, pid});
  };

  RejectionCounts counts;
  StepInbox<transport::TurbineMeasurement> m_in("recorder", ids, ids, check_measurement, counts);
  StepInbox<transport::PlantTruth> truth_in("recorder", ids, ids, {}, counts);
  StepInbox<transport::TurbineCommand> cmd_in("recorder", ids, ids, check_command, counts);
  StepInbox<transport::TurbineStatus> st_in("recorder", ids, ids, check_status, counts);
  std::map<std::int64_t, transport::FarmStatus> farm_status;
  std::vector<transport::TurbineMeasurement> m_scratch;
  std::vector<transport::PlantTruth> truth_scratch;
  std::vector<transport::TurbineCommand> cmd_scratch;
  std::vector<transport::TurbineStatus> st_scratch;
  std::vector<transport::FarmStatus> fs_scratch;
  long k = 0;
  auto drain_data = [&] {
    drain_control();
    m_scratch.clear();
    bus.take_into(m_scratch);
    m_in.offer_all(m_scratch);
    truth_scratch.clear();
    bus.take_into(truth_scratch);
    truth_in.offer_all(truth_scratch);
    cmd_scratch.clear();
    bus.take_into(cmd_scratch);
    cmd_in.offer_all(cmd_scratch);
    st_scratch.clear();
    bus.take_into(st_scratch);
    st_in.offer_all(st_scratch);
    if (schedule.dispatches()) {
      fs_scratch.clear();
      bus.take_into(fs_scratch);
      for (const auto& f : fs_scratch) {
        if (f.step < k || farm_status.count(f.step) || !std::isfinite(f.demand_w)) {
          counts.count(f.step < k                  ? Rejection::kPastStep
                       : std::isfinite(f.demand_w) ? Rejection::kDuplicate
                                                   : Rejection::kNonFinite);
          continue;
        }
        farm_status[f.step] = f;
      }
    }
  };

  const auto t_begin = std::chrono::steady_clock::now();
  auto t_start = t_begin;
  try {
    // Ready at once: what the recorder needs from discovery is checked after the roster, so
    // that a missing participant is named rather than a missing endpoint.
    p.join({}, st.start_timeout);
    // The roster: every participant READY (and the observers the run was told to wait for).
    p.wait_until(
        drain_control,
        [&] {
          for (const auto& e : roster)
            if (!e.announce || e.announce->state != transport::ParticipantState::kReady)
              return false;
          std::size_t ready = 0;
          for (const auto& [pid, a] : observers)
            ready += a.state == transport::ParticipantState::kReady;
          return ready >= static_cast<std::size_t>(st.observers);
        },
        st.start_timeout, 0,
        [&] {
          std::string missing;
          std::size_t count = 0;
          for (const auto& e : roster) {
            if (e.announce && e.announce->state == transport::ParticipantState::kReady) continue;
            if (++count <= 8)
              missing += (missing.empty() ? "" : ", ") + e.name +
                         (e.announce ? " (joined, not ready)" : " (never announced)");
          }
          if (count > 8) missing += " and " + std::to_string(count - 8) + " more";
          if (missing.empty()) missing = "observers";
          return "recorder: missing at start: " + missing;
        });
    p.wait_matched(needs, st.start_timeout);
    record_processes();
    transport::Start start;
    start.run_id = p.identity().run_id;
    start.step = 0;
    start.n_steps = s.steps;
    start.n_turbines = static_cast<std::uint16_t>(n);
    start.dt_ns = static_cast<std::int64_t>(std::llround(s.control_step_s * 1e9));
    start.reference_period_steps = schedule.reference_period_steps();
    bus.publish(start);
    t_start = std::chrono::steady_clock::now();
    run.join_wall_s = std::chrono::duration<double>(t_start - t_begin).count();
    spdlog::info("recorder: run {} started: {} turbines, {} steps", start.run_id, n, s.steps);

    for (k = 0; k <= s.steps; ++k) {
      const bool wants_fs = recorder.expects_farm_status(k);
      p.wait_until(
          drain_data,
          [&] {
            return m_in.complete(k) && truth_in.complete(k) && cmd_in.complete(k) &&
                   st_in.complete(k) && (!wants_fs || farm_status.count(k));
          },
          st.step_timeout, k,
          [&] {
            if (!m_in.complete(k) || !truth_in.complete(k))
              return "plant silent at step " + std::to_string(k);
            const auto missing = !st_in.complete(k) ? st_in.missing(k) : cmd_in.missing(k);
            if (!missing.empty()) {
              std::string who;
              for (std::size_t i = 0; i < missing.size() && i < 8; ++i)
                who += (i ? ", " : "") + std::to_string(missing[i]);
              return std::string(missing.size() == 1 ? "turbine " : "turbines ") + who +
                     " silent at step " + std::to_string(k);
            }
            return "farm controller silent at step " + std::to_string(k);
          });
      const auto fs = farm_status.find(k);
      recorder.add(k, m_in.take(k), truth_in.take(k), cmd_in.take(k), st_in.take(k),
                   fs != farm_status.end() ? &fs->second : nullptr);
      farm_status.erase(farm_status.begin(), farm_status.upper_bound(k));
      if (progress) progress(k, s.steps);
    }
    run.stepping_wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    k = s.steps;
    // Every participant's report (transient-local: it is there even if sent before we looked).
    p.wait_until(
        drain_control,
        [&] {
          for (const auto& e : roster)
            if (!e.report) return false;
          return true;
        },
        st.step_timeout, s.steps,
        [&] {
          std::string missing;
          for (const auto& e : roster)
            if (!e.report) missing += (missing.empty() ? "" : ", ") + e.name;
          return "recorder: no ParticipantReport from " + missing + " after the last step";
        });
    transport::Stop stop;
    stop.run_id = p.identity().run_id;
    stop.step = s.steps;
    stop.reason_code = transport::StopReason::kCompleted;
    stop.reason = "completed";
    bus.publish(stop);
    run.complete = true;
  } catch (const RunAborted& e) {
    run.failure = e.what();
    run.reason = e.reason();
    spdlog::error("recorder: run failed at step {}: {}", k, e.what());
    // A failure seen here (not a Stop from someone else) stops everyone.
    p.fail(e.reason(), e.what(), k);
  }
  if (run.processes.empty()) record_processes();
  std::vector<transport::ParticipantReport> collected;
  for (const auto& e : roster)
    if (e.report) collected.push_back(*e.report);
  transport::ParticipantReport own;
  own.role = Role::kRecorder;
  counts.add_to(own);
  collected.push_back(own);
  run.result = recorder.finish(collected, run.complete);
  if (!run.complete) {
    run.result.summary["failure"] = run.failure;
  }
  return run;
}

}  // namespace farm::sim
