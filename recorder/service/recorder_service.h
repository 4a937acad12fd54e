#pragma once
// The recorder and conductor of a farm run: it waits for the roster (plant, every agent, farm
// controller, `observers` observers), publishes Start, records every step, collects the
// participants' reports and publishes Stop. Lock-step, it files the plant's and the farm
// controller's records; real time, it reads every sender's own samples to list whose were late.
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "recorder/node/recorder.h"
#include "recorder/results/farm_run_result.h"
#include "scenario/farm_scenario.h"
#include "transport/bus.h"
#include "transport/lockstep/participant.h"
#include "transport/lockstep/real_time_clock.h"
#include "transport/lockstep/step_inbox.h"
#include "transport/service/service_settings.h"

namespace farm::sim {

using transport::service::ServiceSettings;

// One process of the run as the conductor saw it announce itself.
struct ProcessRecord {
  transport::Role role = transport::Role::kPlant;
  std::uint16_t turbine_id = 0;
  std::string vendor;
  std::uint32_t pid = 0;
};

struct RecordedRun {
  FarmRunResult result;
  bool complete = false;
  std::string failure;  // why it ended early
  transport::StopReason reason = transport::StopReason::kCompleted;
  std::vector<ProcessRecord> processes;
  double join_wall_s = 0;      // from the recorder's start to the Start (discovery, roster)
  double stepping_wall_s = 0;  // from the Start to the last step recorded
  std::vector<std::string> missing_reports;  // real time: participants lost for good
  std::int64_t start_wall_ns = 0;            // real time: when step 0 began (Start)
};

// Never throws for a failed run: the RecordedRun says what happened, with the series recorded
// so far. `progress(k, steps)` after every recorded step. `series`: where the rows go as they
// are recorded (farmsim run: CSV files in the run's staging folder; in memory by default, for
// callers that read the columns).
RecordedRun run_recorder_service(transport::lockstep::Participant& p, const FarmScenario& s,
                                 const ServiceSettings& settings,
                                 const std::function<void(long, long)>& progress = {},
                                 const SeriesOutput& series = SeriesOutput::in_memory());

// Runs of consecutive steps, per (topic, turbine): the real-time gaps and local-control spells.
class StepRanges {
 public:
  void add(const std::string& what, std::uint16_t turbine, long k);
  std::size_t count() const { return count_; }
  nlohmann::json to_json(const char* what_key, double dt_s) const;

 private:
  std::map<std::pair<std::string, std::uint16_t>, std::vector<std::pair<long, long>>> ranges_;
  std::size_t count_ = 0;
};

// One run of the recorder service (run_recorder_service): the roster, the Start, the steps, the
// reports, the Stop and the results, each a stage of run().
class RecorderService {
 public:
  RecorderService(transport::lockstep::Participant& p, const FarmScenario& s,
                  const ServiceSettings& settings, std::function<void(long, long)> progress,
                  const SeriesOutput& series);
  RecordedRun run();

 private:
  struct RosterEntry {
    transport::Role role;
    std::uint16_t turbine_id;
    std::string name;
    std::optional<transport::Announce> announce;  // the latest
    std::optional<transport::ParticipantReport> report;
  };

  void subscribe();
  // Announces (the roster, observers) and reports; throws RunAborted for a participant of
  // another protocol or scenario, or one that failed where the mode does not survive it.
  void drain_control();
  void record_processes();
  // A record (PlantRecord, StatusRecord) is filed whole or rejected whole, once (not once per
  // entry): `bad` is its own check; its step and duplicates are judged by `inbox`, an inbox its
  // first entry goes to; `file` offers its entries.
  // A record not written by the holder of role `from` is rejected as a foreign writer's.
  template <class R, class Bad, class Inbox, class File>
  void file_whole(const transport::Received<R>& r, transport::Role from, Bad bad,
                  const Inbox& inbox, std::uint16_t first_id, File&& file);
  void file_record(const transport::Received<transport::PlantRecord>& r);
  void file_status_record(const transport::Received<transport::StatusRecord>& r);
  void drain_data();
  bool roster_ready() const;
  std::string missing_at_start() const;
  void wait_for_roster();
  void publish_start();
  void record_real_time_steps();
  void record_lock_step_steps();
  void collect_reports();
  void publish_stop();
  void finish_results();

  transport::lockstep::Participant& p_;
  transport::Bus& bus_;
  const FarmScenario& s_;
  const ServiceSettings& st_;
  std::function<void(long, long)> progress_;
  const std::vector<std::uint16_t> ids_;
  const std::size_t n_;
  const std::uint64_t hash_;
  const bool dispatches_;
  Recorder recorder_;
  RecordedRun run_;

  std::vector<RosterEntry> roster_;
  std::map<std::uint32_t, transport::Announce> observers_;  // by pid
  std::vector<transport::lockstep::MatchNeed> needs_;
  std::vector<transport::Announce> announces_;
  std::vector<transport::Received<transport::ParticipantReport>> reports_;

  transport::lockstep::RejectionCounts counts_;
  std::uint32_t late_ = 0;  // real time: samples that came after their step was closed
  StepRanges gaps_, local_control_;
  std::optional<transport::lockstep::RealTimeClock> clock_;
  std::chrono::nanoseconds grace_;
  std::vector<std::optional<transport::TurbineCommand>> last_cmd_;
  std::vector<std::optional<transport::TurbineStatus>> last_st_;
  transport::lockstep::StepInbox<transport::TurbineMeasurement> m_in_;
  transport::lockstep::StepInbox<transport::PlantTruth> truth_in_;
  transport::lockstep::StepInbox<transport::TurbineCommand> cmd_in_;
  transport::lockstep::StepInbox<transport::TurbineStatus> st_in_;
  std::map<std::int64_t, transport::FarmStatus> farm_status_;
  std::vector<transport::Received<transport::TurbineMeasurement>> m_scratch_;
  std::vector<transport::Received<transport::PlantTruth>> truth_scratch_;
  std::vector<transport::Received<transport::TurbineCommand>> cmd_scratch_;
  std::vector<transport::Received<transport::TurbineStatus>> st_scratch_;
  std::vector<transport::Received<transport::FarmStatus>> fs_scratch_;
  std::vector<transport::Received<transport::PlantRecord>> rec_scratch_;
  std::vector<transport::Received<transport::StatusRecord>> st_rec_scratch_;
  long k_ = 0;
  std::chrono::steady_clock::time_point t_begin_, t_start_;
};

}  // namespace farm::sim
