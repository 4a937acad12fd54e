// The recorder and conductor of a farm run (recorder_service.h).
#include "recorder/service/recorder_service.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

#include "scenario/farm_references.h"
#include "transport/lockstep/plant_records.h"
#include "transport/lockstep/status_records.h"

namespace farm::sim {

using transport::Role;
using transport::Topic;
using namespace transport::lockstep;

namespace {

std::string participant_name(Role role, std::uint16_t turbine_id) {
  if (role == Role::kAgent) return "agent of turbine " + std::to_string(turbine_id);
  return std::string(role_name(role));
}

}  // namespace

void StepRanges::add(const std::string& what, std::uint16_t turbine, long k) {
  auto& v = ranges_[{what, turbine}];
  if (!v.empty() && v.back().second == k - 1) {
    v.back().second = k;
  } else {
    v.emplace_back(k, k);
  }
  ++count_;
}

nlohmann::json StepRanges::to_json(const char* what_key, double dt_s) const {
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

RecordedRun run_recorder_service(Participant& p, const FarmScenario& s, const ServiceSettings& st,
                                 const std::function<void(long, long)>& progress,
                                 const SeriesOutput& series) {
  return RecorderService(p, s, st, progress, series).run();
}

RecorderService::RecorderService(Participant& p, const FarmScenario& s, const ServiceSettings& st,
                                 std::function<void(long, long)> progress,
                                 const SeriesOutput& series)
    : p_(p),
      bus_(p.bus()),
      s_(s),
      st_(st),
      progress_(std::move(progress)),
      ids_(turbine_ids(s)),
      n_(ids_.size()),
      hash_(scenario_hash(s)),
      dispatches_(s.farm_controller.has_value()),
      recorder_(s, series),
      grace_(std::llround(s.real_time.recorder_grace_s * 1e9)),
      last_cmd_(n_),
      last_st_(n_),
      m_in_("recorder", ids_, ids_, check_measurement, counts_),
      truth_in_("recorder", ids_, ids_, {}, counts_),
      cmd_in_("recorder", ids_, ids_, check_command, counts_),
      st_in_("recorder", ids_, ids_, check_status, counts_) {
  roster_.push_back({Role::kPlant, 0, "plant", {}, {}});
  for (auto id : ids_)
    roster_.push_back({Role::kAgent, id, participant_name(Role::kAgent, id), {}, {}});
  roster_.push_back({Role::kFarmController, 0, "farm controller", {}, {}});
}

void RecorderService::subscribe() {
  bus_.subscribe(Topic::kParticipantReport);
  if (st_.real_time) {
    // Real time: every sender's own samples, to see whose were late or missing.
    bus_.subscribe(Topic::kTurbineStatus);
    needs_.push_back({Topic::kTurbineStatus, true, n_});
    bus_.subscribe(Topic::kTurbineMeasurement);
    bus_.subscribe(Topic::kPlantTruth);
    bus_.subscribe(Topic::kTurbineCommand);
    needs_.push_back({Topic::kTurbineMeasurement, true, 1});
    needs_.push_back({Topic::kPlantTruth, true, 1});
    needs_.push_back({Topic::kTurbineCommand, true, n_});
  } else {
    // Lock-step: the plant's records (measurements, truths, the commands it applied) and the
    // farm controller's (the agents' statuses).
    bus_.subscribe(Topic::kPlantRecord);
    needs_.push_back({Topic::kPlantRecord, true, 1});
    bus_.subscribe(Topic::kStatusRecord);
    needs_.push_back({Topic::kStatusRecord, true, 1});
  }
  if (dispatches_) {
    bus_.subscribe(Topic::kFarmStatus);
    needs_.push_back({Topic::kFarmStatus, true, 1});
  }
  bus_.advertise(Topic::kStart);
}

void RecorderService::drain_control() {
  // The announcements the roster accepted: of this run, each from its role's holder.
  announces_ = p_.take_announces();
  for (const auto& a : announces_) {
    if (a.role == Role::kObserver) {
      observers_[a.pid] = a;
      continue;
    }
    if (a.run_id != p_.identity().run_id) continue;
    for (auto& e : roster_) {
      if (e.role != a.role || e.turbine_id != a.turbine_id) continue;
      if (a.protocol_version != kProtocolVersion) {
        throw RunAborted(transport::StopReason::kFailed,
                         e.name + " speaks lock-step protocol " +
                             std::to_string(a.protocol_version) + ", the recorder " +
                             std::to_string(kProtocolVersion),
                         0);
      }
      if (a.scenario_hash != hash_) {
        throw RunAborted(transport::StopReason::kFailed,
                         e.name + " (pid " + std::to_string(a.pid) +
                             ") loaded another scenario than the recorder (scenario hash differs)",
                         0);
      }
      if (a.state == transport::ParticipantState::kFailed) {
        // Real time survives a lost agent or farm controller (the plant's loss shows as its
        // silence, with the step); lock-step does not.
        if (!st_.real_time || e.role == Role::kPlant)
          throw RunAborted(transport::StopReason::kFailed, e.name + " failed", a.step);
        if (!e.announce || e.announce->state != transport::ParticipantState::kFailed)
          spdlog::warn("recorder: {} (pid {}) failed at step {}; real time: the run goes on",
                       e.name, a.pid, a.step);
      }
      e.announce = a;
    }
  }
  reports_.clear();
  bus_.take_received_into(reports_);
  for (const auto& [writer, r] : reports_) {
    if (r.run_id != p_.identity().run_id) continue;
    const RoleKey key{r.role, r.role == Role::kAgent ? r.turbine_id : std::uint16_t{0}};
    if (auto why = p_.roster().check(key, writer)) {
      counts_.count(Rejection::kForeignWriter);
      spdlog::warn("recorder: rejected ParticipantReport of {}: {}", role_key_name(key), *why);
      continue;
    }
    for (auto& e : roster_)
      if (e.role == r.role && e.turbine_id == r.turbine_id) e.report = r;
  }
}

void RecorderService::record_processes() {
  run_.processes.clear();
  run_.processes.push_back({Role::kRecorder, 0, std::string(to_string(bus_.options().vendor)),
                            static_cast<std::uint32_t>(::getpid())});
  for (const auto& e : roster_)
    if (e.announce)
      run_.processes.push_back({e.role, e.turbine_id, e.announce->vendor, e.announce->pid});
  for (const auto& [pid, a] : observers_)
    run_.processes.push_back({Role::kObserver, 0, a.vendor, pid});
}

template <class R, class Bad, class Inbox, class File>
void RecorderService::file_whole(const transport::Received<R>& received, Role from, Bad bad,
                                 const Inbox& inbox, std::uint16_t first_id, File&& file) {
  const R& r = received.sample;
  // Its writer first: a record not from the holder of `from` is not looked at further.
  if (auto why = p_.roster().check({from, 0}, received.writer))
    bad = std::pair<Rejection, std::string>{Rejection::kForeignWriter, *why};
  if (!bad && r.step < inbox.next_step())
    bad = std::pair<Rejection, std::string>{Rejection::kPastStep, "step already completed"};
  if (!bad && inbox.has(r.step, first_id))
    bad = std::pair<Rejection, std::string>{Rejection::kDuplicate,
                                            "a second record of this block and step"};
  if (bad) {
    counts_.count(bad->first);
    spdlog::warn("recorder: rejected {} block {} at step {}: {}",
                 topic_name(transport::topic_of<R>), r.block, r.step, bad->second);
    return;
  }
  file();
}

void RecorderService::file_record(const transport::Received<transport::PlantRecord>& received) {
  const auto& r = received.sample;
  file_whole(received, Role::kPlant, check_plant_record(r, ids_), m_in_,
             r.measurements[0].turbine_id, [&] {
               for (std::size_t j = 0; j < r.count; ++j) {
                 m_in_.offer(r.measurements[j]);
                 truth_in_.offer(r.truths[j]);
                 cmd_in_.offer(r.commands[j]);
               }
             });
}

void RecorderService::file_status_record(
    const transport::Received<transport::StatusRecord>& received) {
  const auto& r = received.sample;
  file_whole(received, Role::kFarmController, check_status_record(r, ids_), st_in_,
             r.statuses[0].turbine_id, [&] {
               for (std::size_t j = 0; j < r.count; ++j) st_in_.offer(r.statuses[j]);
             });
}

void RecorderService::drain_data() {
  drain_control();
  if (st_.real_time) {
    m_scratch_.clear();
    bus_.take_received_into(m_scratch_);
    m_in_.offer_all(m_scratch_);
    truth_scratch_.clear();
    bus_.take_received_into(truth_scratch_);
    truth_in_.offer_all(truth_scratch_);
    cmd_scratch_.clear();
    bus_.take_received_into(cmd_scratch_);
    cmd_in_.offer_all(cmd_scratch_);
    st_scratch_.clear();
    bus_.take_received_into(st_scratch_);
    st_in_.offer_all(st_scratch_);
  } else {
    rec_scratch_.clear();
    bus_.take_received_into(rec_scratch_);
    for (const auto& r : rec_scratch_) file_record(r);
    st_rec_scratch_.clear();
    bus_.take_received_into(st_rec_scratch_);
    for (const auto& r : st_rec_scratch_) file_status_record(r);
  }
  if (dispatches_) {
    fs_scratch_.clear();
    bus_.take_received_into(fs_scratch_);
    for (const auto& [writer, f] : fs_scratch_) {
      if (auto why = p_.roster().check({Role::kFarmController, 0}, writer)) {
        counts_.count(Rejection::kForeignWriter);
        spdlog::warn("recorder: rejected FarmStatus at step {}: {}", f.step, *why);
        continue;
      }
      if (f.step < k_ || farm_status_.count(f.step) || !std::isfinite(f.demand_w)) {
        counts_.count(f.step < k_                 ? Rejection::kPastStep
                      : std::isfinite(f.demand_w) ? Rejection::kDuplicate
                                                  : Rejection::kNonFinite);
        continue;
      }
      farm_status_[f.step] = f;
    }
  }
}

bool RecorderService::roster_ready() const {
  for (const auto& e : roster_)
    if (!e.announce || e.announce->state != transport::ParticipantState::kReady) return false;
  std::size_t ready = 0;
  for (const auto& [pid, a] : observers_) ready += a.state == transport::ParticipantState::kReady;
  return ready >= static_cast<std::size_t>(st_.observers);
}

std::string RecorderService::missing_at_start() const {
  std::string missing;
  std::size_t count = 0;
  for (const auto& e : roster_) {
    if (e.announce && e.announce->state == transport::ParticipantState::kReady) continue;
    if (++count <= 8)
      missing += (missing.empty() ? "" : ", ") + e.name +
                 (e.announce ? " (joined, not ready)" : " (never announced)");
  }
  if (count > 8) missing += " and " + std::to_string(count - 8) + " more";
  if (missing.empty()) missing = "observers";
  return "recorder: missing at start: " + missing;
}

void RecorderService::wait_for_roster() {
  auto drain = [this] { drain_control(); };
  // Ready at once: what the recorder needs from discovery is checked after the roster, so
  // that a missing participant is named rather than a missing endpoint.
  p_.join({}, st_.start_timeout);
  // The roster: every participant READY (and the observers the run was told to wait for).
  p_.wait_until(
      drain, [this] { return roster_ready(); }, st_.start_timeout, 0,
      [this] { return missing_at_start(); });
  p_.wait_matched(needs_, st_.start_timeout);
  // Matched is not ready: a reader drops data that arrives before the first heartbeat of a
  // writer it has just matched (cross-vendor; docs/protocol.md, "Discovery"). Every READY
  // process has matched all it needs; 2 s, many heartbeat periods of either vendor (50 ms Fast,
  // 100 ms Cyclone), lets those heartbeats land before the first data. A stalled machine can
  // still lose the race: then the run fails loudly on its step timeout, it never computes from
  // a missing sample.
  p_.wait_until_deadline(
      drain, [] { return false; },
      std::chrono::steady_clock::now() + std::chrono::milliseconds(2000), 0);
}

void RecorderService::publish_start() {
  record_processes();
  transport::Start start;
  start.run_id = p_.identity().run_id;
  start.step = 0;
  start.n_steps = s_.steps;
  start.n_turbines = static_cast<std::uint16_t>(n_);
  start.dt_ns = control_step_ns(s_);
  start.reference_period_steps = reference_period_steps(s_);
  start.real_time = st_.real_time;
  if (st_.real_time) {
    start.start_wall_ns = RealTimeClock::start_in(
        std::chrono::nanoseconds(std::llround(s_.real_time.start_lead_s * 1e9)));
    clock_.emplace(start);
    run_.start_wall_ns = start.start_wall_ns;
  }
  bus_.publish(start);
  t_start_ = std::chrono::steady_clock::now();
  run_.join_wall_s = std::chrono::duration<double>(t_start_ - t_begin_).count();
  spdlog::info("recorder: run {} started: {} turbines, {} steps", start.run_id, n_, s_.steps);
}

void RecorderService::record_real_time_steps() {
  auto drain = [this] { drain_data(); };
  long& k = k_;
  for (k = 0; k <= s_.steps; ++k) {
    // Real time: the plant sets the pace (a silent plant fails the run after the step
    // timeout); what the others have not sent by the step's end plus the grace is a gap, filled
    // with their last sample so that every series keeps one row per step.
    const bool wants_fs = recorder_.expects_farm_status(k);
    p_.wait_until_deadline(
        drain,
        [&] {
          return m_in_.complete(k) && truth_in_.complete(k) && cmd_in_.complete(k) &&
                 st_in_.complete(k) && (!wants_fs || farm_status_.count(k));
        },
        clock_->step_begin(k + 1) + grace_, k);
    p_.wait_until(
        drain, [&] { return m_in_.complete(k) && truth_in_.complete(k); }, st_.step_timeout, k,
        [&] {
          return "recorder: plant lost: no TurbineMeasurement or PlantTruth of step " +
                 std::to_string(k);
        });
    auto m = m_in_.take(k);
    auto cmds = cmd_in_.take_available(k);
    auto sts = st_in_.take_available(k);
    std::vector<transport::TurbineCommand> cmd(n_);
    std::vector<transport::TurbineStatus> stv(n_);
    for (std::size_t i = 0; i < n_; ++i) {
      if (cmds[i])
        last_cmd_[i] = cmds[i];
      else
        gaps_.add("TurbineCommand", ids_[i], k);
      if (sts[i])
        last_st_[i] = sts[i];
      else
        gaps_.add("TurbineStatus", ids_[i], k);
      cmd[i] = last_cmd_[i].value_or(transport::TurbineCommand{ids_[i], k, 0.0, 0.0});
      if (last_st_[i]) {
        stv[i] = *last_st_[i];
      } else {
        stv[i].turbine_id = ids_[i];
      }
      cmd[i].step = stv[i].step = k;
      if (m[i].local_control) local_control_.add("local_control", ids_[i], k);
    }
    const auto fs = farm_status_.find(k);
    if (wants_fs && fs == farm_status_.end()) gaps_.add("FarmStatus", 0, k);
    recorder_.add(k, m, truth_in_.take(k), cmd, stv,
                  fs != farm_status_.end() ? &fs->second : nullptr);
    farm_status_.erase(farm_status_.begin(), farm_status_.upper_bound(k));
    if (progress_) progress_(k, s_.steps);
  }
}

void RecorderService::record_lock_step_steps() {
  auto drain = [this] { drain_data(); };
  long& k = k_;
  for (k = 0; k <= s_.steps; ++k) {
    const bool wants_fs = recorder_.expects_farm_status(k);
    p_.wait_until(
        drain,
        [&] {
          return m_in_.complete(k) && truth_in_.complete(k) && cmd_in_.complete(k) &&
                 st_in_.complete(k) && (!wants_fs || farm_status_.count(k));
        },
        transport::service::bystander_step_timeout(st_.step_timeout), k,
        [&] {
          // The statuses come from the farm controller, a whole step at a time, and the
          // measurements from the plant, which waits for every agent's command: a silent agent
          // holds back both, and the plant and the farm controller, which wait for it, name it.
          // The recorder sees only who of those two is behind.
          const bool plant_done = m_in_.complete(k);
          const bool statuses_done = st_in_.complete(k);
          if (!plant_done && !statuses_done)
            return "plant and farm controller silent at step " + std::to_string(k) +
                   " (an agent they wait for, or both)";
          if (!plant_done) return "plant silent at step " + std::to_string(k);
          return "farm controller silent at step " + std::to_string(k);
        });
    const auto fs = farm_status_.find(k);
    recorder_.add(k, m_in_.take(k), truth_in_.take(k), cmd_in_.take(k), st_in_.take(k),
                  fs != farm_status_.end() ? &fs->second : nullptr);
    farm_status_.erase(farm_status_.begin(), farm_status_.upper_bound(k));
    if (progress_) progress_(k, s_.steps);
  }
}

void RecorderService::collect_reports() {
  auto drain = [this] { drain_control(); };
  auto all_reported = [this] {
    for (const auto& e : roster_)
      if (!e.report) return false;
    return true;
  };
  // Every participant's report (transient-local: it is there even if sent before we looked).
  // Real time: a participant lost for good sends none; after a while the run ends without it.
  if (st_.real_time) {
    p_.wait_until_deadline(
        drain, all_reported,
        std::chrono::steady_clock::now() +
            std::min<std::chrono::nanoseconds>(st_.step_timeout, std::chrono::seconds(10)),
        s_.steps);
    for (auto& e : roster_) {
      if (e.report) continue;
      spdlog::warn("recorder: no ParticipantReport from {} (lost in the run)", e.name);
      run_.missing_reports.push_back(e.name);
      e.report = transport::ParticipantReport{};
      e.report->role = e.role;
      e.report->turbine_id = e.turbine_id;
    }
  }
  p_.wait_until(drain, all_reported, st_.step_timeout, s_.steps, [this] {
    std::string missing;
    for (const auto& e : roster_)
      if (!e.report) missing += (missing.empty() ? "" : ", ") + e.name;
    return "recorder: no ParticipantReport from " + missing + " after the last step";
  });
}

void RecorderService::publish_stop() {
  transport::Stop stop;
  stop.run_id = p_.identity().run_id;
  stop.step = s_.steps;
  stop.reason_code = transport::StopReason::kCompleted;
  stop.reason = "completed";
  bus_.publish(stop);
}

void RecorderService::finish_results() {
  if (run_.processes.empty()) record_processes();
  std::vector<transport::ParticipantReport> collected;
  for (const auto& e : roster_)
    if (e.report) collected.push_back(*e.report);
  transport::ParticipantReport own;
  own.role = Role::kRecorder;
  counts_.add_to(own);
  p_.control_rejections().add_to(own);
  collected.push_back(own);
  run_.result = recorder_.finish(collected, run_.complete);
  if (!run_.complete) {
    run_.result.summary["failure"] = run_.failure;
  }
  if (!st_.real_time) return;
  nlohmann::json rt;
  std::uint64_t late_total = late_;
  std::uint32_t entries = 0, retakes = 0;
  nlohmann::json late_by = nlohmann::json::object();
  for (const auto& e : roster_) {
    if (!e.report) continue;
    late_by[e.name] = e.report->late_inputs;
    late_total += e.report->late_inputs;
    entries += e.report->safe_mode_entries;
    retakes += e.report->retakes;
  }
  late_by["recorder"] = late_;
  rt["late_inputs"] = late_by;
  rt["late_inputs_total"] = late_total;
  rt["safe_mode_entries"] = entries;
  rt["retakes"] = retakes;
  rt["gap_samples"] = gaps_.count();
  rt["gaps"] = gaps_.to_json("topic", s_.control_step_s);
  rt["local_control"] = local_control_.to_json(nullptr, s_.control_step_s);
  rt["missing_reports"] = run_.missing_reports;
  run_.result.summary["real_time"] = rt;
}

RecordedRun RecorderService::run() {
  subscribe();
  if (st_.real_time) {
    // Real time: every sender's own samples, each from its role's holder.
    m_in_.expect_writers(p_.roster().writers_of(Role::kPlant));
    truth_in_.expect_writers(p_.roster().writers_of(Role::kPlant));
    cmd_in_.expect_writers(p_.roster().writers_of(Role::kAgent));
    st_in_.expect_writers(p_.roster().writers_of(Role::kAgent));
  }
  if (st_.real_time) {
    cmd_in_.count_past_as_late(&late_);
    st_in_.count_past_as_late(&late_);
  }
  t_begin_ = std::chrono::steady_clock::now();
  t_start_ = t_begin_;
  try {
    wait_for_roster();
    publish_start();
    if (st_.real_time)
      record_real_time_steps();
    else
      record_lock_step_steps();
    run_.stepping_wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start_).count();
    k_ = s_.steps;
    collect_reports();
    publish_stop();
    run_.complete = true;
  } catch (const RunAborted& e) {
    run_.failure = e.what();
    run_.reason = e.reason();
    spdlog::error("recorder: run failed at step {}: {}", k_, e.what());
    // A failure seen here (not a Stop from someone else) stops everyone.
    p_.fail(e.reason(), e.what(), k_);
  }
  finish_results();
  return std::move(run_);
}

}  // namespace farm::sim
