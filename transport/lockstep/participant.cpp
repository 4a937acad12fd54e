#include "transport/lockstep/participant.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <optional>
#include <type_traits>
#include <utility>

namespace farm::transport::lockstep {

namespace {
using Clock = std::chrono::steady_clock;
// Setup waits (matching) poll the discovery counters, which have no wake-up of their own: first
// every kMatchPollFirst, then twice as long each time up to kMatchPollLongest, so that a hundred
// processes joining on two cores do not take the CPU that discovery itself needs.
constexpr auto kMatchPollFirst = std::chrono::milliseconds(1);
constexpr auto kMatchPollLongest = std::chrono::milliseconds(50);
// Data waits wake at least this often to run the watchdog and see an interrupt.
constexpr auto kWatchdogPeriod = std::chrono::milliseconds(200);
// ... and run the watchdog at most this often when data keeps waking them.
constexpr auto kWatchdogMinInterval = std::chrono::milliseconds(50);
// The recorder and observers take the samples at most this often (set_min_drain_interval).
constexpr auto kOffCriticalPathDrainInterval = std::chrono::milliseconds(1);

std::int64_t steady_ns(Clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

std::string vendor_name(const Bus& bus) {
  return std::string(to_string(bus.options().vendor));
}
}  // namespace

std::string_view role_name(Role role) {
  switch (role) {
    case Role::kPlant:
      return "plant";
    case Role::kAgent:
      return "agent";
    case Role::kFarmController:
      return "farm controller";
    case Role::kRecorder:
      return "recorder";
    case Role::kObserver:
      return "observer";
  }
  return "unknown role";
}

Participant::Participant(Bus& bus, Identity identity, const std::atomic<bool>* stop_requested)
    : bus_(bus),
      id_(std::move(identity)),
      stop_requested_(stop_requested),
      roster_(id_.name, id_.run_id, bus, control_counts_),
      min_drain_interval_(id_.role == Role::kRecorder || id_.role == Role::kObserver
                              ? kOffCriticalPathDrainInterval
                              : std::chrono::nanoseconds::zero()) {
  if (const char* dir = std::getenv("FARM_LOCKSTEP_TIMES"); dir && *dir) {
    times_dir_ = dir;
    record_times_ = true;
  }
  bus_.subscribe(Topic::kStart);
  bus_.subscribe(Topic::kStop);
  bus_.subscribe(Topic::kAnnounce);
  bus_.advertise(Topic::kAnnounce);
  bus_.advertise(Topic::kStop);
}

Participant::~Participant() {
  if (!times_dir_.empty()) write_step_times();
}

void Participant::write_step_times() const noexcept {
  try {
    std::string name(role_name(id_.role));
    for (auto& c : name)
      if (c == ' ') c = '_';
    if (id_.role == Role::kAgent) name += "-" + std::to_string(id_.turbine_id);
    const std::string path = times_dir_ + "/" + name + "-" + std::to_string(::getpid()) + ".csv";
    std::ofstream out(path);
    out << "step,ready_ns,blocked_ns\n";
    for (const auto& t : times_) out << t.step << ',' << t.ready_ns << ',' << t.blocked_ns << '\n';
    if (!out) spdlog::warn("{}: could not write the step times to {}", id_.name, path);
  } catch (const std::exception& e) {
    spdlog::warn("{}: could not write the step times: {}", id_.name, e.what());
  }
}

void Participant::run_watchdog() {
  if (!watchdog_) return;
  const auto now = Clock::now();
  if (now - last_watchdog_ < kWatchdogMinInterval) return;
  last_watchdog_ = now;
  watchdog_();
}

void Participant::announce(ParticipantState state, std::int64_t step) {
  Announce a;
  a.role = id_.role;
  a.turbine_id = id_.turbine_id;
  a.step = step;
  a.state = state;
  a.protocol_version = kProtocolVersion;
  a.vendor = vendor_name(bus_);
  a.pid = static_cast<std::uint32_t>(::getpid());
  a.run_id = id_.run_id;
  a.scenario_hash = id_.scenario_hash;
  bus_.publish(a);
}

void Participant::check_stop_and_interrupt(std::int64_t step) {
  if (stop_requested_ && stop_requested_->load())
    throw RunAborted(StopReason::kInterrupted, id_.name + ": interrupted", step);
  drain_own_topics();
  for (const auto& s : stops_) {
    if (s.run_id != id_.run_id) continue;
    throw RunAborted(s.reason_code, s.reason.empty() ? "stopped by the conductor" : s.reason,
                     s.step);
  }
  stops_.clear();
}

std::optional<bool> Participant::control_from(const WriterId& writer, bool stop) const {
  if (writer.known() && writer.participant == bus_.local_participant()) return true;
  if (!roster_.has_conductor()) return std::nullopt;
  if (roster_.is_conductor(writer)) return true;
  // The conductor hears a failing participant's Stop (and publishes its own).
  return stop && id_.role == Role::kRecorder && roster_.is_member(writer);
}

template <class T>
void Participant::file_control(std::vector<Received<T>>& in, std::vector<Received<T>>& waiting,
                               std::vector<T>& accepted) {
  bus_.take_received_into(in);
  in.insert(in.begin(), std::make_move_iterator(waiting.begin()),
            std::make_move_iterator(waiting.end()));
  waiting.clear();
  for (auto& r : in) {
    if (r.sample.run_id != id_.run_id) continue;
    const auto ok = control_from(r.writer, std::is_same_v<T, Stop>);
    if (!ok) {
      waiting.push_back(std::move(r));
    } else if (*ok) {
      accepted.push_back(std::move(r.sample));
    } else {
      control_counts_.count(Rejection::kForeignWriter);
      spdlog::warn("{}: rejected {} (step {}): foreign writer: {}, not the conductor", id_.name,
                   topic_name(topic_of<T>), r.sample.step, roster_.describe(r.writer));
    }
  }
  in.clear();
}

void Participant::drain_own_topics() {
  // Start, Stop and Announce are this class's subscriptions, so it empties them before every
  // wait: a sample left in any queue makes Bus::wait return at once, and a wait loop would spin
  // (the conductor receives its own Start, which nobody else would take). The announcements
  // first: a Start or Stop is judged by the roster they make.
  bus_.take_received_into(announce_in_);
  for (const auto& a : announce_in_)
    if (roster_.offer(a)) accepted_announces_.push_back(a.sample);
  announce_in_.clear();
  roster_.refresh();
  file_control(stop_in_, stops_waiting_, stops_);
  file_control(start_in_, starts_waiting_, starts_);
  if (starts_.size() > 1) starts_.erase(starts_.begin(), starts_.end() - 1);
}

std::vector<Announce> Participant::take_announces() {
  drain_own_topics();
  return std::exchange(accepted_announces_, {});
}

void Participant::join(const std::vector<MatchNeed>& needs, std::chrono::nanoseconds timeout,
                       const std::vector<RoleNeed>& roles) {
  announce(ParticipantState::kJoining, 0);
  wait_matched(needs, timeout, roles);
  announce(ParticipantState::kReady, 0);
}

void Participant::wait_matched(const std::vector<MatchNeed>& needs,
                               std::chrono::nanoseconds timeout,
                               const std::vector<RoleNeed>& roles_needed) {
  std::vector<RoleNeed> roles = roles_needed;
  roles.push_back({Role::kRecorder, 0});
  const auto deadline = Clock::now() + timeout;
  std::chrono::nanoseconds poll = kMatchPollFirst;
  for (;;) {
    check_stop_and_interrupt(0);
    std::string missing;
    for (const auto& n : needs) {
      const std::size_t have =
          n.reader ? bus_.matched_writers(n.topic) : bus_.matched_readers(n.topic);
      if (have < n.count) {
        missing += (missing.empty() ? "" : ", ") + std::string(topic_name(n.topic)) +
                   (n.reader ? " reader: " : " writer: ") + std::to_string(have) + " of " +
                   std::to_string(n.count) + (n.reader ? " writers" : " readers");
      }
    }
    std::size_t unknown = 0;
    for (const auto& r : roles) {
      if (roster_.holder({r.role, r.turbine_id})) continue;
      if (++unknown <= 4)
        missing += (missing.empty() ? "" : ", ") + role_key_name({r.role, r.turbine_id}) +
                   " not announced";
    }
    if (unknown > 4) missing += " and " + std::to_string(unknown - 4) + " more not announced";
    if (missing.empty()) break;
    if (Clock::now() > deadline) {
      const std::string why =
          id_.name + ": the run's other participants were not discovered (" + missing + ")";
      fail(StopReason::kTimeout, why, 0);
      throw RunAborted(StopReason::kTimeout, why, 0);
    }
    std::this_thread::sleep_for(poll);
    poll = std::min<std::chrono::nanoseconds>(2 * poll, kMatchPollLongest);
  }
}

Start Participant::wait_start(std::chrono::nanoseconds timeout) {
  std::optional<Start> start;
  auto drain = [&] {
    drain_own_topics();  // the conductor's Starts of this run, and what was kept before
    for (const auto& s : starts_) start = s;
    starts_.clear();
  };
  wait_impl(
      drain, [&] { return start.has_value(); }, timeout, 0,
      [&] { return id_.name + ": no Start from the conductor"; }, false);
  return *start;
}

void Participant::wait_until(const std::function<void()>& drain, const std::function<bool()>& ready,
                             std::chrono::nanoseconds timeout, std::int64_t step,
                             const std::function<std::string()>& describe_missing) {
  wait_impl(drain, ready, timeout, step, describe_missing, true);
}

void Participant::wait_impl(const std::function<void()>& drain, const std::function<bool()>& ready,
                            std::chrono::nanoseconds timeout, std::int64_t step,
                            const std::function<std::string()>& describe_missing, bool timed) {
  const auto begin = Clock::now();
  const auto deadline = begin + timeout;
  for (;;) {
    try {
      drain();
      if (ready()) {
        if (timed && record_times_) {
          const auto now = Clock::now();
          times_.push_back({step, steady_ns(now), steady_ns(now) - steady_ns(begin)});
        }
        return;
      }
    } catch (const RunAborted&) {
      // A drain that sees a failure (the recorder: an Announce FAILED) ends the run, but the
      // failing participant's Stop, published just before, says why: it wins if it is here.
      check_stop_and_interrupt(step);
      throw;
    }
    check_stop_and_interrupt(step);
    run_watchdog();
    const auto now = Clock::now();
    if (now >= deadline) {
      const std::string why =
          describe_missing() + " within " +
          std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(timeout).count() /
                         1000.0) +
          " s";
      fail(StopReason::kTimeout, why, step);
      throw RunAborted(StopReason::kTimeout, why, step);
    }
    if (now < last_wake_ + min_drain_interval_) {
      // Off the critical path, woken less than an interval ago: let samples gather, then (not
      // ready yet) wait for the step.
      std::this_thread::sleep_until(std::min(last_wake_ + min_drain_interval_, deadline));
      continue;
    }
    // The receive path checks ready() as samples arrive and wakes this thread once
    // (Bus::wait_ready).
    try {
      bus_.wait_ready(std::min<std::chrono::nanoseconds>(deadline - now, kWatchdogPeriod), drain,
                      ready);
    } catch (const RunAborted&) {  // thrown by drain() on the receive path: as above
      check_stop_and_interrupt(step);
      throw;
    }
    last_wake_ = Clock::now();
  }
}

void Participant::run_steps(const std::function<void()>& drain, const std::function<bool()>& ready,
                            const std::function<bool()>& act, std::chrono::nanoseconds timeout,
                            const std::function<std::int64_t()>& step,
                            const std::function<std::string()>& describe_missing) {
  // Written by timed_act, on the receive path while this thread blocks in act_when_ready (whose
  // waiter mutex orders it before this thread reads them) or on this thread.
  bool done = false;
  auto last_step_end = Clock::now();
  const std::function<bool()> timed_act = [&] {
    if (record_times_) {
      const auto now = Clock::now();
      times_.push_back({step(), steady_ns(now), steady_ns(now) - steady_ns(last_step_end)});
    }
    done = !act();
    last_step_end = Clock::now();
    return !done;
  };
  const bool on_receive_path = !watchdog_ && min_drain_interval_ == std::chrono::nanoseconds(0);
  for (;;) {
    try {
      drain();
      while (!done && ready()) {
        timed_act();
        if (!done) drain();
      }
    } catch (const RunAborted&) {  // as in wait_impl: the failing participant's Stop says why
      check_stop_and_interrupt(step());
      throw;
    }
    if (done) return;
    check_stop_and_interrupt(step());
    run_watchdog();
    const auto now = Clock::now();
    if (now >= last_step_end + timeout) {
      const std::string why =
          describe_missing() + " within " +
          std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(timeout).count() /
                         1000.0) +
          " s";
      fail(StopReason::kTimeout, why, step());
      throw RunAborted(StopReason::kTimeout, why, step());
    }
    // Acting on the receive path, the wait ends exactly a timeout after the last step (the bus
    // restarts it at every act), so that of two participants the one whose input stopped first
    // times out first and is the one that names the culprit; a Stop or a signal ends it sooner.
    const auto wait_for =
        std::min<std::chrono::nanoseconds>(last_step_end + timeout - now, kWatchdogPeriod);
    try {
      if (on_receive_path) {
        bus_.act_when_ready(last_step_end + timeout - now, drain, ready, timed_act);
      } else if (now < last_wake_ + min_drain_interval_) {  // as in wait_impl
        std::this_thread::sleep_until(std::min(last_wake_ + min_drain_interval_, now + wait_for));
      } else {
        bus_.wait_ready(wait_for, drain, ready);
        last_wake_ = Clock::now();
      }
    } catch (const RunAborted&) {
      check_stop_and_interrupt(step());
      throw;
    }
    if (done) return;
  }
}

bool Participant::wait_until_deadline(const std::function<void()>& drain,
                                      const std::function<bool()>& ready,
                                      std::chrono::steady_clock::time_point deadline,
                                      std::int64_t step) {
  for (;;) {
    try {
      drain();
      if (ready()) return true;
    } catch (const RunAborted&) {  // as in wait_impl: the failing participant's Stop says why
      check_stop_and_interrupt(step);
      throw;
    }
    check_stop_and_interrupt(step);
    run_watchdog();
    const auto now = Clock::now();
    if (now >= deadline) return false;
    try {
      bus_.wait_ready(std::min<std::chrono::nanoseconds>(deadline - now, kWatchdogPeriod), drain,
                      ready);
    } catch (const RunAborted&) {
      check_stop_and_interrupt(step);
      throw;
    }
  }
}

bool Participant::finish(ParticipantReport report, std::int64_t last_step,
                         std::chrono::nanoseconds timeout) {
  report.role = id_.role;
  report.turbine_id = id_.turbine_id;
  report.run_id = id_.run_id;
  report.step = last_step;
  drain_own_topics();
  control_counts_.add_to(report);
  bus_.publish(report);
  announce(ParticipantState::kLeaving, last_step);
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    if (stop_requested_ && stop_requested_->load()) return false;
    drain_own_topics();
    for (const auto& s : stops_)
      if (s.run_id == id_.run_id) return true;
    stops_.clear();
    run_watchdog();
    const auto now = Clock::now();
    if (now >= deadline) return false;
    bus_.wait(std::min<std::chrono::nanoseconds>(deadline - now, kWatchdogPeriod));
  }
}

void Participant::fail(StopReason reason, const std::string& why, std::int64_t step) {
  try {
    Stop s;
    s.run_id = id_.run_id;
    s.step = step;
    s.reason_code = reason;
    // Stop.reason is bounded (string<64>); the full text goes to the log.
    s.reason = why.substr(0, kMaxStringBytes);
    bus_.publish(s);
    announce(ParticipantState::kFailed, step);
  } catch (const std::exception& e) {
    spdlog::error("{}: could not publish the Stop: {}", id_.name, e.what());
  }
}

// ---- signals ----------------------------------------------------------------------------------

ShutdownSignals::ShutdownSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGUSR2);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  thread_ = std::thread([this, set] {
    for (;;) {
      int sig = 0;
      if (sigwait(&set, &sig) != 0) continue;
      if (quit_.load()) return;
      if (sig == SIGUSR2) continue;
      signal_.store(sig);
      requested_.store(true);
      std::lock_guard lock(bus_mutex_);  // attach(nullptr) waits for this interrupt
      if (bus_) bus_->interrupt();
    }
  });
}

ShutdownSignals::~ShutdownSignals() {
  quit_.store(true);
  pthread_kill(thread_.native_handle(), SIGUSR2);
  thread_.join();
}

void ShutdownSignals::attach(Bus* bus) {
  std::lock_guard lock(bus_mutex_);
  bus_ = bus;
  if (bus && requested_.load()) bus->interrupt();
}

}  // namespace farm::transport::lockstep
