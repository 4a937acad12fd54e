#pragma once
// Participant: one process's side of the lock-step protocol (docs/protocol.md, "Lock-step"),
// over any Bus:
//   1. join: create the endpoints, announce STATE_JOINING, wait until discovery has matched every
//      endpoint the run needs (readers with their writers, writers with their readers: a volatile
//      sample sent before both sides matched is lost), announce STATE_READY;
//   2. the conductor (the recorder) waits for the whole roster READY and publishes Start;
//   3. steps: each participant waits, per step, for its complete input set (StepInbox), computes,
//      publishes its outputs stamped with the step;
//   4. end: publish the ParticipantReport, announce STATE_LEAVING, wait for the conductor's Stop
//      (it comes once the recorder has everything), delete the endpoints.
// Every wait has a deadline: a participant missing at start or silent during the run makes the
// waiting side fail with RunAborted naming who and at which step, and it publishes a Stop so
// that every other process ends too. A Stop of the run ends every wait with RunAborted. An
// interrupt (SIGINT/SIGTERM, see ShutdownSignals) ends it with reason kInterrupted.
//
// Who is heard (roster.h): the participant reads every Announce of the run into its Roster.
// A Start counts only from the conductor (the holder of the recorder's role); a Stop only from
// the conductor, and at the conductor from any participant holding a role of the run (a
// failing participant's Stop, which the conductor then publishes as its own). Any other is
// rejected (kForeignWriter, logged with its writer; a Start or Stop that comes before the
// conductor is known waits for it). The role code takes the accepted announcements with
// take_announces() and checks its inputs' writers with roster().writers_of().
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "transport/bus.h"
#include "transport/lockstep/roster.h"
#include "transport/lockstep/step_inbox.h"

namespace farm::transport::lockstep {

// 2: FarmReference.hold_steps (an agent needs a reference only where the one in force ends).
inline constexpr std::uint16_t kProtocolVersion = 2;

// The run ended before its last step: a Stop arrived, a deadline passed or the user interrupted.
class RunAborted : public std::runtime_error {
 public:
  RunAborted(StopReason reason, const std::string& what, std::int64_t step)
      : std::runtime_error(what), reason_(reason), step_(step) {}
  StopReason reason() const { return reason_; }
  std::int64_t step() const { return step_; }

 private:
  StopReason reason_;
  std::int64_t step_;
};

// One discovery condition of the join: at least `count` matched endpoints on `topic`'s reader
// (matched writers) or writer (matched readers).
struct MatchNeed {
  Topic topic;
  bool reader = true;
  std::size_t count = 1;
};

// One role the join must know the holder of before it announces READY (its inputs' writers).
struct RoleNeed {
  Role role = Role::kPlant;
  std::uint16_t turbine_id = 0;
};

// One wait_until of a step, for the optional per-step timing (Participant::record_step_times).
struct StepTiming {
  std::int64_t step = 0;
  std::int64_t ready_ns = 0;    // when the step's inputs were complete: steady clock (Linux
                                // CLOCK_MONOTONIC, the same clock in every process of a host)
  std::int64_t blocked_ns = 0;  // how long the wait took, from the call to ready_ns
};

struct Identity {
  Role role = Role::kPlant;
  std::uint16_t turbine_id = 0;
  std::string run_id;
  std::uint64_t scenario_hash = 0;
  std::string name;  // for messages: "plant", "agent of turbine 3", ...
};

class Participant {
 public:
  // `stop_requested`: set by the signal thread (ShutdownSignals) before it interrupts the bus.
  Participant(Bus& bus, Identity identity, const std::atomic<bool>* stop_requested = nullptr);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  Bus& bus() { return bus_; }
  const Identity& identity() const { return id_; }

  void announce(ParticipantState state, std::int64_t step);

  // Join: announces JOINING, waits for the matches and for the roster to name the holder of
  // every role in `roles` (the conductor's always), announces READY.
  void join(const std::vector<MatchNeed>& needs, std::chrono::nanoseconds timeout,
            const std::vector<RoleNeed>& roles = {});
  // Waits until discovery has matched `needs` and the roster knows `roles` (join's middle
  // part), failing with a Stop after `timeout`.
  void wait_matched(const std::vector<MatchNeed>& needs, std::chrono::nanoseconds timeout,
                    const std::vector<RoleNeed>& roles = {});

  // The run's roster as this participant has learnt it (roster.h).
  const Roster& roster() const { return roster_; }
  // The announcements the roster accepted since the last call (oldest first), for a role that
  // follows the others' states (the recorder, the real-time farm controller).
  std::vector<Announce> take_announces();
  // Run control and announcements this participant rejected (foreign writers); finish() adds
  // them to the report.
  const RejectionCounts& control_rejections() const { return control_counts_; }
  // Waits for the conductor's Start of this run.
  Start wait_start(std::chrono::nanoseconds timeout);

  // Waits until ready() is true, calling drain() (which takes the step's samples from the bus)
  // after every wake-up and once before waiting. Throws RunAborted on a Stop of this run, on
  // interrupt, or when `timeout` passes without ready() (the message is `describe_missing()`,
  // and this participant publishes a Stop saying so).
  void wait_until(const std::function<void()>& drain, const std::function<bool()>& ready,
                  std::chrono::nanoseconds timeout, std::int64_t step,
                  const std::function<std::string()>& describe_missing);

  // The steps of a lock-step loop: whenever ready() is true, act() runs one step (takes its
  // inputs, computes, publishes) and returns whether another follows. Where the bus allows
  // (Bus::act_when_ready: over DDS, when no watchdog is set and the minimum drain interval is 0)
  // act() runs on the bus's receive thread, the moment the inputs are complete; else on this
  // thread, as wait_until() would. drain() runs after every delivery or wake-up. Throws as
  // wait_until() does, when `timeout` passes without a step (the message is describe_missing()
  // for step(), the step being waited for), and rethrows what drain(), ready() or act() throws.
  void run_steps(const std::function<void()>& drain, const std::function<bool()>& ready,
                 const std::function<bool()>& act, std::chrono::nanoseconds timeout,
                 const std::function<std::int64_t()>& step,
                 const std::function<std::string()>& describe_missing);

  // Real time: waits until ready() or until `deadline`, whichever first (true: ready), calling
  // drain() as wait_until does. Throws RunAborted on a Stop of this run or on interrupt; a
  // deadline is not a failure here (the caller holds the last inputs and counts them late).
  bool wait_until_deadline(const std::function<void()>& drain, const std::function<bool()>& ready,
                           std::chrono::steady_clock::time_point deadline, std::int64_t step);

  // The end of a completed run: publishes the report and LEAVING, then waits (up to `timeout`)
  // for the conductor's Stop. Returns false if none came.
  bool finish(ParticipantReport report, std::int64_t last_step, std::chrono::nanoseconds timeout);

  // Publishes a Stop of this run (a failure seen here) and announces FAILED.
  void fail(StopReason reason, const std::string& why, std::int64_t step);

  // Called while wait_until and finish wait (e.g. the launcher checks its children): at most
  // every 50 ms, on the first wake-up after that, and at least every 200 ms while nothing
  // arrives. Not on every wake-up: a step wakes a participant several times, and a watchdog that
  // reaps children or reads /proc would cost more than the step.
  void set_watchdog(std::function<void()> watchdog) { watchdog_ = std::move(watchdog); }

  // How long wait_until and run_steps let samples gather after a wake-up (0: they wait with
  // Bus::wait_ready at once, which wakes the thread once its input set is complete, or in
  // run_steps act on the receive path). Nobody waits for the recorder and the observers (they
  // only record), so theirs is 1 ms, to leave the CPU to the participants on the lock-step's
  // critical path (2 cores, N + 3 processes): woken less than an interval ago and not ready, they
  // sleep out the interval, then wait for their step with wait_ready. Steps shorter than the
  // interval: several steps per wake-up; longer ones: two wake-ups a step, not one per interval.
  // Others: 0.
  void set_min_drain_interval(std::chrono::nanoseconds interval) { min_drain_interval_ = interval; }

  // Optional per-step timing (diagnostics, bench/cosim): while on, every wait_until (not
  // wait_start) appends its step, when its condition held and how long it blocked. The
  // environment variable FARM_LOCKSTEP_TIMES=DIR turns it on for every participant of the
  // process, which then writes its records to DIR/<role>[-<turbine>]-<pid>.csv ("step,ready_ns,
  // blocked_ns", one line per wait, in call order) when it is destroyed.
  void record_step_times(bool on) { record_times_ = on; }
  const std::vector<StepTiming>& step_times() const { return times_; }

 private:
  void check_stop_and_interrupt(std::int64_t step);
  void drain_own_topics();
  void run_watchdog();
  void wait_impl(const std::function<void()>& drain, const std::function<bool()>& ready,
                 std::chrono::nanoseconds timeout, std::int64_t step,
                 const std::function<std::string()>& describe_missing, bool timed);
  void write_step_times() const noexcept;

  // Whether a Start (Stop) of `writer` counts; nullopt: not known yet (no conductor yet).
  std::optional<bool> control_from(const WriterId& writer, bool stop) const;
  template <class T>
  void file_control(std::vector<Received<T>>& in, std::vector<Received<T>>& waiting,
                    std::vector<T>& accepted);

  Bus& bus_;
  Identity id_;
  const std::atomic<bool>* stop_requested_;
  std::function<void()> watchdog_;
  RejectionCounts control_counts_;  // guarded by the roster's protocol: drained on one thread
  Roster roster_;
  std::vector<Received<Announce>> announce_in_;
  std::vector<Announce> accepted_announces_;
  std::vector<Received<Stop>> stop_in_, stops_waiting_;
  std::vector<Received<Start>> start_in_, starts_waiting_;
  std::vector<Stop> stops_;
  std::vector<Start> starts_;  // drained while waiting (the latest kept) until wait_start
  std::chrono::nanoseconds min_drain_interval_;
  std::chrono::steady_clock::time_point last_wake_{};  // the last return from Bus::wait_ready
  std::chrono::steady_clock::time_point last_watchdog_{};
  bool record_times_ = false;
  std::string times_dir_;  // FARM_LOCKSTEP_TIMES
  std::vector<StepTiming> times_;
};

// Blocks SIGINT and SIGTERM in the calling thread (call it first in main, before any thread
// starts, so every thread inherits the mask) and waits for them in a thread of its own, which
// sets the flag and interrupts the bus: no work happens in a signal handler.
class ShutdownSignals {
 public:
  ShutdownSignals();
  ~ShutdownSignals();
  ShutdownSignals(const ShutdownSignals&) = delete;
  ShutdownSignals& operator=(const ShutdownSignals&) = delete;
  // The bus to interrupt when a signal comes (set once it exists; nullptr to clear). Returns once
  // an interrupt of the bus attached before is over, so the caller may then destroy that bus.
  void attach(Bus* bus);
  const std::atomic<bool>& requested() const { return requested_; }
  int signal_number() const { return signal_.load(); }

 private:
  std::atomic<bool> requested_{false};
  std::atomic<int> signal_{0};
  std::mutex bus_mutex_;
  Bus* bus_ = nullptr;  // guarded by bus_mutex_
  std::atomic<bool> quit_{false};
  std::thread thread_;
};

// Attaches a bus to ShutdownSignals for its own lifetime (nullptr signals: nothing). Declared
// after the bus, it detaches before the bus is destroyed, on every way out of the scope.
class AttachedBus {
 public:
  AttachedBus(ShutdownSignals* signals, Bus* bus) : signals_(signals) {
    if (signals_) signals_->attach(bus);
  }
  ~AttachedBus() {
    if (signals_) signals_->attach(nullptr);
  }
  AttachedBus(const AttachedBus&) = delete;
  AttachedBus& operator=(const AttachedBus&) = delete;

 private:
  ShutdownSignals* signals_;
};

std::string_view role_name(Role role);

}  // namespace farm::transport::lockstep
