// The recorder and conductor of a lock-step run (services.h).
#include <spdlog/spdlog.h>

#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "farmsim/lib/cosim/plant_records.h"
#include "farmsim/lib/cosim/real_time_clock.h"
#include "farmsim/lib/cosim/services.h"
#include "farmsim/lib/cosim/status_records.h"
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

// Runs of consecutive steps, per (topic, turbine): the real-time gaps and local-control spells.
class StepRanges {
 public:
  void add(const std::string& what, std::uint16_t turbine, long k) {
    auto& v = ranges_[{what, turbine}];
    if (!v.empty() && v.back().second == k - 1) {
      v.back().second = k;
    } else {
      v.emplace_back(k, k);
    }
    ++count_;
  }
  std::size_t count() const { return count_; }
  nlohmann::json to_json(const char* what_key, double dt_s) const {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& [key, v] : ranges_) {
      for (const auto& [a, b] : v) {
        nlohmann::json j;
        if (what_key) j[what_key] = key.first;
        j["turbine"] = key.second;
        j["from_step"] = a;
        j["to_step"] = b;
        j["steps"] = b - a + 1;
        j["from_s"] = static_cast<double>(a) * dt_s;
        j["to_s"] = static_cast<double>(b) * dt_s;
        out.push_back(j);
      }
    }
    return out;
  }

 private:
  std::map<std::pair<std::string, std::uint16_t>, std::vector<std::pair<long, long>>> ranges_;
  std::size_t count_ = 0;
};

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
  std::vector<MatchNeed> needs;
  if (st.real_time) {
    // Real time: every sender's own samples, to see whose were late or missing.
    bus.subscribe(Topic::kTurbineStatus);
    needs.push_back({Topic::kTurbineStatus, true, n});
    bus.subscribe(Topic::kTurbineMeasurement);
    bus.subscribe(Topic::kPlantTruth);
    bus.subscribe(Topic::kTurbineCommand);
    needs.push_back({Topic::kTurbineMeasurement, true, 1});
    needs.push_back({Topic::kPlantTruth, true, 1});
    needs.push_back({Topic::kTurbineCommand, true, n});
  } else {
    // Lock-step: the plant's records (measurements, truths, the commands it applied) and the
    // farm controller's (the agents' statuses).
    bus.subscribe(Topic::kPlantRecord);
    needs.push_back({Topic::kPlantRecord, true, 1});
    bus.subscribe(Topic::kStatusRecord);
    needs.push_back({Topic::kStatusRecord, true, 1});
  }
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
          // Real time survives a lost agent or farm controller (the plant's loss shows as its
          // silence, with the step); lock-step does not.
          if (!st.real_time || e.role == Role::kPlant)
            throw RunAborted(transport::StopReason::kFailed, e.name + " failed", a.step);
          if (!e.announce || e.announce->state != transport::ParticipantState::kFailed)
            spdlog::warn("recorder: {} (pid {}) failed at step {}; real time: the run goes on",
                         e.name, a.pid, a.step);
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
  std::uint32_t late = 0;  // real time: samples that came after their step was closed
  StepRanges gaps, local_control;
  std::optional<RealTimeClock> clock;
  const auto grace = std::chrono::nanoseconds(std::llround(s.real_time.recorder_grace_s * 1e9));
  std::vector<std::optional<transport::TurbineCommand>> last_cmd(n);
  std::vector<std::optional<transport::TurbineStatus>> last_st(n);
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
  std::vector<transport::PlantRecord> rec_scratch;
  std::vector<transport::StatusRecord> st_rec_scratch;
  if (st.real_time) {
    cmd_in.count_past_as_late(&late);
    st_in.count_past_as_late(&late);
  }
  long k = 0;
  // A record (PlantRecord, StatusRecord) is filed whole or rejected whole, once (not once per
  // entry): `bad` is its own check; its step and duplicates are judged by `inbox`, an inbox its
  // first entry goes to; `file` offers its entries.
  auto file_whole = [&](const auto& r, auto bad, const auto& inbox, std::uint16_t first_id,
                        auto&& file) {
    using R = std::remove_cvref_t<decltype(r)>;
    if (!bad && r.step < inbox.next_step())
      bad = std::pair<Rejection, std::string>{Rejection::kPastStep, "step already completed"};
    if (!bad && inbox.has(r.step, first_id))
      bad = std::pair<Rejection, std::string>{Rejection::kDuplicate,
                                              "a second record of this block and step"};
    if (bad) {
      counts.count(bad->first);
      spdlog::warn("recorder: rejected {} block {} at step {}: {}",
                   topic_name(transport::topic_of<R>), r.block, r.step, bad->second);
      return;
    }
    file();
  };
  auto file_record = [&](const transport::PlantRecord& r) {
    file_whole(r, check_plant_record(r, ids), m_in, r.measurements[0].turbine_id, [&] {
      for (std::size_t j = 0; j < r.count; ++j) {
        m_in.offer(r.measurements[j]);
        truth_in.offer(r.truths[j]);
        cmd_in.offer(r.commands[j]);
      }
    });
  };
  auto file_status_record = [&](const transport::StatusRecord& r) {
    file_whole(r, check_status_record(r, ids), st_in, r.statuses[0].turbine_id, [&] {
      for (std::size_t j = 0; j < r.count; ++j) st_in.offer(r.statuses[j]);
    });
  };
  auto drain_data = [&] {
    drain_control();
    if (st.real_time) {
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
    } else {
      rec_scratch.clear();
      bus.take_into(rec_scratch);
      for (const auto& r : rec_scratch) file_record(r);
      st_rec_scratch.clear();
      bus.take_into(st_rec_scratch);
      for (const auto& r : st_rec_scratch) file_status_record(r);
    }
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
    // Matched is not ready: a reader drops data that arrives before the first heartbeat of a
    // writer it has just matched (cross-vendor, interop_pitfalls.md section 4; seen here: an
    // agent on Cyclone lost the Fast farm controller's step-0 reference once in a CI run, and
    // the run failed on its timeout). Every READY process has matched all it needs; one
    // heartbeat period of each vendor (50 ms Fast, 100 ms Cyclone) several times over lets those
    // heartbeats land before the first data. A stalled machine can still lose the race: then the
    // run fails loudly on its step timeout, it never computes from a missing sample. 2 s, not the
    // 0.5 s it was: since discovery is linear in the farm (launcher.h, ParticipantSlots) the
    // processes are READY within a fraction of a second of their first match, and a CI run under
    // load lost a Fast plant's step-0 sample to a Cyclone agent once with 0.5 s.
    p.wait_until_deadline(
        drain_control, [] { return false; },
        std::chrono::steady_clock::now() + std::chrono::milliseconds(2000), 0);
    record_processes();
    transport::Start start;
    start.run_id = p.identity().run_id;
    start.step = 0;
    start.n_steps = s.steps;
    start.n_turbines = static_cast<std::uint16_t>(n);
    start.dt_ns = static_cast<std::int64_t>(std::llround(s.control_step_s * 1e9));
    start.reference_period_steps = schedule.reference_period_steps();
    start.real_time = st.real_time;
    if (st.real_time) {
      start.start_wall_ns = RealTimeClock::start_in(
          std::chrono::nanoseconds(std::llround(s.real_time.start_lead_s * 1e9)));
      clock.emplace(start);
      run.start_wall_ns = start.start_wall_ns;
    }
    bus.publish(start);
    t_start = std::chrono::steady_clock::now();
    run.join_wall_s = std::chrono::duration<double>(t_start - t_begin).count();
    spdlog::info("recorder: run {} started: {} turbines, {} steps", start.run_id, n, s.steps);

    for (k = 0; k <= s.steps && st.real_time; ++k) {
      // Real time: the plant sets the pace (a silent plant fails the run after the step
      // timeout); what the others have not sent by the step's end plus the grace is a gap, filled
      // with their last sample so that every series keeps one row per step.
      const bool wants_fs = recorder.expects_farm_status(k);
      p.wait_until_deadline(
          drain_data,
          [&] {
            return m_in.complete(k) && truth_in.complete(k) && cmd_in.complete(k) &&
                   st_in.complete(k) && (!wants_fs || farm_status.count(k));
          },
          clock->step_begin(k + 1) + grace, k);
      p.wait_until(
          drain_data, [&] { return m_in.complete(k) && truth_in.complete(k); }, st.step_timeout, k,
          [&] {
            return "recorder: plant lost: no TurbineMeasurement or PlantTruth of step " +
                   std::to_string(k);
          });
      auto m = m_in.take(k);
      auto cmds = cmd_in.take_available(k);
      auto sts = st_in.take_available(k);
      std::vector<transport::TurbineCommand> cmd(n);
      std::vector<transport::TurbineStatus> stv(n);
      for (std::size_t i = 0; i < n; ++i) {
        if (cmds[i])
          last_cmd[i] = cmds[i];
        else
          gaps.add("TurbineCommand", ids[i], k);
        if (sts[i])
          last_st[i] = sts[i];
        else
          gaps.add("TurbineStatus", ids[i], k);
        cmd[i] = last_cmd[i].value_or(transport::TurbineCommand{ids[i], k, 0.0, 0.0});
        if (last_st[i]) {
          stv[i] = *last_st[i];
        } else {
          stv[i].turbine_id = ids[i];
        }
        cmd[i].step = stv[i].step = k;
        if (m[i].local_control) local_control.add("local_control", ids[i], k);
      }
      const auto fs = farm_status.find(k);
      if (wants_fs && fs == farm_status.end()) gaps.add("FarmStatus", 0, k);
      recorder.add(k, m, truth_in.take(k), cmd, stv,
                   fs != farm_status.end() ? &fs->second : nullptr);
      farm_status.erase(farm_status.begin(), farm_status.upper_bound(k));
      if (progress) progress(k, s.steps);
    }
    for (k = 0; k <= s.steps && !st.real_time; ++k) {
      const bool wants_fs = recorder.expects_farm_status(k);
      p.wait_until(
          drain_data,
          [&] {
            return m_in.complete(k) && truth_in.complete(k) && cmd_in.complete(k) &&
                   st_in.complete(k) && (!wants_fs || farm_status.count(k));
          },
          bystander_step_timeout(st.step_timeout), k,
          [&] {
            // The statuses come from the farm controller, a whole step at a time, and the
            // measurements from the plant, which waits for every agent's command: a silent agent
            // holds back both, and the plant and the farm controller, which wait for it, name it.
            // The recorder sees only who of those two is behind.
            const bool plant_done = m_in.complete(k);
            const bool statuses_done = st_in.complete(k);
            if (!plant_done && !statuses_done)
              return "plant and farm controller silent at step " + std::to_string(k) +
                     " (an agent they wait for, or both)";
            if (!plant_done) return "plant silent at step " + std::to_string(k);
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
    // Real time: a participant lost for good sends none; after a while the run ends without it.
    if (st.real_time) {
      p.wait_until_deadline(
          drain_control,
          [&] {
            for (const auto& e : roster)
              if (!e.report) return false;
            return true;
          },
          std::chrono::steady_clock::now() +
              std::min<std::chrono::nanoseconds>(st.step_timeout, std::chrono::seconds(10)),
          s.steps);
      for (auto& e : roster) {
        if (e.report) continue;
        spdlog::warn("recorder: no ParticipantReport from {} (lost in the run)", e.name);
        run.missing_reports.push_back(e.name);
        e.report = transport::ParticipantReport{};
        e.report->role = e.role;
        e.report->turbine_id = e.turbine_id;
      }
    }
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
  if (st.real_time) {
    nlohmann::json rt;
    std::uint64_t late_total = late;
    std::uint32_t entries = 0, retakes = 0;
    nlohmann::json late_by = nlohmann::json::object();
    for (const auto& e : roster) {
      if (!e.report) continue;
      late_by[e.name] = e.report->late_inputs;
      late_total += e.report->late_inputs;
      entries += e.report->safe_mode_entries;
      retakes += e.report->retakes;
    }
    late_by["recorder"] = late;
    rt["late_inputs"] = late_by;
    rt["late_inputs_total"] = late_total;
    rt["safe_mode_entries"] = entries;
    rt["retakes"] = retakes;
    rt["gap_samples"] = gaps.count();
    rt["gaps"] = gaps.to_json("topic", s.control_step_s);
    rt["local_control"] = local_control.to_json(nullptr, s.control_step_s);
    rt["missing_reports"] = run.missing_reports;
    run.result.summary["real_time"] = rt;
  }
  return run;
}

}  // namespace farm::sim
