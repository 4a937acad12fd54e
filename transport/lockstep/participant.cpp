#include "transport/lockstep/participant.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include <optional>

namespace farm::transport::lockstep {

namespace {
using Clock = std::chrono::steady_clock;
// Setup waits (matching) poll the discovery counters, which have no wake-up of their own.
constexpr auto kMatchPoll = std::chrono::milliseconds(5);
// Data waits wake at least this often to run the watchdog and see an interrupt.
constexpr auto kWatchdogPeriod = std::chrono::milliseconds(200);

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
    : bus_(bus), id_(std::move(identity)), stop_requested_(stop_requested) {
  bus_.subscribe(Topic::kStart);
  bus_.subscribe(Topic::kStop);
  bus_.advertise(Topic::kAnnounce);
  bus_.advertise(Topic::kStop);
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
  bus_.take_into(stops_);
  for (const auto& s : stops_) {
    if (s.run_id != id_.run_id) continue;
    throw RunAborted(s.reason_code, s.reason.empty() ? "stopped by the conductor" : s.reason,
                     s.step);
  }
  stops_.clear();
}

void Participant::join(const std::vector<MatchNeed>& needs, std::chrono::nanoseconds timeout) {
  announce(ParticipantState::kJoining, 0);
  wait_matched(needs, timeout);
  announce(ParticipantState::kReady, 0);
}

void Participant::wait_matched(const std::vector<MatchNeed>& needs,
                               std::chrono::nanoseconds timeout) {
  const auto deadline = Clock::now() + timeout;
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
    if (missing.empty()) break;
    if (Clock::now() > deadline) {
      const std::string why =
          id_.name + ": the run's other participants were not discovered (" + missing + ")";
      fail(StopReason::kTimeout, why, 0);
      throw RunAborted(StopReason::kTimeout, why, 0);
    }
    std::this_thread::sleep_for(kMatchPoll);
  }
}

Start Participant::wait_start(std::chrono::nanoseconds timeout) {
  std::vector<Start> starts;
  std::optional<Start> start;
  wait_until(
      [&] {
        bus_.take_into(starts);
        for (const auto& s : starts)
          if (s.run_id == id_.run_id) start = s;
        starts.clear();
      },
      [&] { return start.has_value(); }, timeout, 0,
      [&] { return id_.name + ": no Start from the conductor"; });
  return *start;
}

void Participant::wait_until(const std::function<void()>& drain, const std::function<bool()>& ready,
                             std::chrono::nanoseconds timeout, std::int64_t step,
                             const std::function<std::string()>& describe_missing) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    drain();
    if (ready()) return;
    check_stop_and_interrupt(step);
    if (watchdog_) watchdog_();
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
    bus_.wait(std::min<std::chrono::nanoseconds>(deadline - now, kWatchdogPeriod));
  }
}

bool Participant::wait_until_deadline(const std::function<void()>& drain,
                                      const std::function<bool()>& ready,
                                      std::chrono::steady_clock::time_point deadline,
                                      std::int64_t step) {
  for (;;) {
    drain();
    if (ready()) return true;
    check_stop_and_interrupt(step);
    if (watchdog_) watchdog_();
    const auto now = Clock::now();
    if (now >= deadline) return false;
    bus_.wait(std::min<std::chrono::nanoseconds>(deadline - now, kWatchdogPeriod));
  }
}

bool Participant::finish(ParticipantReport report, std::int64_t last_step,
                         std::chrono::nanoseconds timeout) {
  report.role = id_.role;
  report.turbine_id = id_.turbine_id;
  report.run_id = id_.run_id;
  report.step = last_step;
  bus_.publish(report);
  announce(ParticipantState::kLeaving, last_step);
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    if (stop_requested_ && stop_requested_->load()) return false;
    bus_.take_into(stops_);
    for (const auto& s : stops_)
      if (s.run_id == id_.run_id) return true;
    stops_.clear();
    if (watchdog_) watchdog_();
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
      if (Bus* b = bus_.load()) b->interrupt();
    }
  });
}

ShutdownSignals::~ShutdownSignals() {
  quit_.store(true);
  pthread_kill(thread_.native_handle(), SIGUSR2);
  thread_.join();
}

void ShutdownSignals::attach(Bus* bus) {
  bus_.store(bus);
  if (bus && requested_.load()) bus->interrupt();
}

}  // namespace farm::transport::lockstep
