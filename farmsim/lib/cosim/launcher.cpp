#include "farmsim/lib/cosim/launcher.h"

#include <fcntl.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <thread>

#include "scenario/farm_references.h"
#include "transport/domain_lease.h"

namespace farm::sim {

namespace fs = std::filesystem;
using transport::Role;

fs::path default_service_dir() {
  if (const char* d = std::getenv("FARM_SERVICE_DIR"); d && *d) return d;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : self.parent_path();
}

namespace {

using Clock = std::chrono::steady_clock;

std::string describe_status(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return "signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
  return "status " + std::to_string(status);
}

// fork + exec with the child's output in `log`, tied to this process's life.
int spawn(const fs::path& exe, const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  std::string exe_s = exe.string();
  argv.push_back(exe_s.data());
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    // Child: die with the launcher; undo the launcher's blocked signals (ShutdownSignals), so
    // the service gets its SIGINT/SIGTERM; output to the log.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    sigset_t all;
    sigfillset(&all);
    ::sigprocmask(SIG_UNBLOCK, &all, nullptr);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
    }
    // Nothing else of the launcher's reaches the service: the recorder's DDS sockets exist
    // before the children start, and a hundred services holding them open would keep its ports
    // bound after it is gone. (Best effort: a kernel older than 5.11 refuses the flag.)
    ::close_range(3, ~0U, CLOSE_RANGE_CLOEXEC);
    ::execv(exe_s.c_str(), argv.data());
    std::fprintf(stderr, "cannot start %s: %s\n", exe_s.c_str(), std::strerror(errno));
    ::_exit(127);
  }
  return pid;
}

std::string vendor_for(const LaunchOptions& o, Role role, std::size_t process_index) {
  const std::optional<std::string>* override_v = nullptr;
  if (role == Role::kPlant) override_v = &o.plant_vendor;
  if (role == Role::kAgent) override_v = &o.agents_vendor;
  if (role == Role::kFarmController) override_v = &o.farm_controller_vendor;
  if (role == Role::kRecorder) override_v = &o.recorder_vendor;
  if (override_v && *override_v) return **override_v;
  if (o.vendor == "mixed") return process_index % 2 == 0 ? "cyclone" : "fast";
  return o.vendor;
}

void check_vendor(const std::string& v, const char* what) {
  if (v != "fast" && v != "cyclone" && v != "mixed")
    throw std::invalid_argument(std::string(what) + ": expected fast, cyclone or mixed, got '" + v +
                                "'");
}

}  // namespace

ParticipantSlots participant_slots(std::size_t turbines, int observers) {
  const std::size_t processes = turbines + 3 + static_cast<std::size_t>(std::max(observers, 0));
  if (processes > static_cast<std::size_t>(transport::kMaxParticipantsPerHost)) {
    throw std::invalid_argument(
        "a run over DDS on one host has at most " +
        std::to_string(transport::kMaxParticipantsPerHost - 3) + " turbines (this farm has " +
        std::to_string(turbines) + "): the loopback discovery probes " +
        std::to_string(transport::kMaxParticipantsPerHost) + " participants per host");
  }
  const int wanted = static_cast<int>(processes) + 2;
  return ParticipantSlots{std::clamp(wanted, transport::kDefaultParticipantsPerHost,
                                     transport::kMaxParticipantsPerHost),
                          turbines};
}

LaunchResult launch_and_record(const FarmScenario& s, const fs::path& file, const LaunchOptions& o,
                               const std::function<void(long, long)>& progress,
                               transport::lockstep::ShutdownSignals* signals) {
  check_vendor(o.vendor, "--dds");
  for (const auto* v :
       {&o.plant_vendor, &o.agents_vendor, &o.farm_controller_vendor, &o.recorder_vendor})
    if (*v && **v == "mixed")
      throw std::invalid_argument("a per-role vendor is fast or cyclone, not mixed");
    else if (*v)
      check_vendor(**v, "per-role vendor");
  const auto ids = turbine_ids(s);
  const ParticipantSlots slots = participant_slots(ids.size(), o.settings.observers);
  const int per_host = slots.participants_per_host;

  LaunchResult out;
  std::optional<transport::DomainLease> lease;
  if (o.domain_id) {
    out.domain_id = *o.domain_id;
  } else {
    lease.emplace(transport::DomainLease::acquire(transport::kRunDomainFirst,
                                                  transport::kRunDomainLast, ::getpid()));
    out.domain_id = lease->id();
  }
  out.run_id =
      o.run_id.empty() ? s.name.substr(0, 40) + "-" + std::to_string(::getpid()) : o.run_id;
  out.recorder_vendor = vendor_for(o, Role::kRecorder, 0);
  fs::create_directories(o.log_dir);

  auto common = [&](const std::string& vendor) {
    std::vector<std::string> a = {
        "--scenario",
        fs::absolute(file).string(),
        "--dds",
        vendor,
        "--domain",
        std::to_string(out.domain_id),
        "--participants-per-host",
        std::to_string(per_host),
        "--run-id",
        out.run_id,
        "--observers",
        std::to_string(o.settings.observers),
        "--start-timeout-s",
        std::to_string(std::chrono::duration<double>(o.settings.start_timeout).count()),
        "--step-timeout-s",
        std::to_string(std::chrono::duration<double>(o.settings.step_timeout).count())};
    if (!o.peers.empty()) {
      std::string list;
      for (const auto& p : o.peers) list += (list.empty() ? "" : ",") + p;
      a.push_back("--peers");
      a.push_back(list);
    }
    if (o.settings.real_time) a.push_back("--real-time");
    return a;
  };
  // The children, in process order: plant, agents, farm controller (the recorder is index 0).
  std::vector<ChildProcess> wanted;
  auto child = [&](Role role, std::uint16_t id, std::string name, std::size_t index) {
    ChildProcess c;
    c.role = role;
    c.turbine_id = id;
    c.name = std::move(name);
    c.vendor = vendor_for(o, role, index);
    wanted.push_back(c);
  };
  child(Role::kPlant, 0, "plant", 1);
  for (std::size_t i = 0; i < ids.size(); ++i)
    child(Role::kAgent, ids[i], "agent_" + std::to_string(ids[i]), 2 + i);
  child(Role::kFarmController, 0, "farm_controller", 2 + ids.size());
  // Fixed participant indices and hub-only announcements (ParticipantSlots) when this launcher
  // starts every process of the run: a process started elsewhere takes the lowest free index,
  // and with several of them that could be one of the slots before its child binds it.
  const bool fixed_slots = o.external.empty() && o.network != transport::Network::kMulticast;
  if (fixed_slots) {
    std::size_t agents = 0;
    for (auto& c : wanted) {
      c.participant_index = c.role == Role::kPlant            ? slots.plant()
                            : c.role == Role::kFarmController ? slots.farm_controller()
                                                              : slots.agent(agents++);
    }
  }
  auto is_external = [&](const ChildProcess& c) {
    if (c.role == Role::kPlant) return o.external.count("plant") > 0;
    if (c.role == Role::kFarmController) return o.external.count("farm_controller") > 0;
    return o.external.count("agents") > 0 ||
           o.external.count("agent:" + std::to_string(c.turbine_id)) > 0;
  };

  // The recorder's participant exists before any child, so the children find it at once.
  transport::BusOptions bo;
  bo.vendor = transport::parse_vendor(out.recorder_vendor);
  bo.domain_id = out.domain_id;
  bo.participants_per_host = per_host;
  bo.participant_name = "recorder";
  if (fixed_slots) bo.participant_index = out.recorder_participant_index = slots.recorder();
  bo.turbines = ids;  // per-turbine routing: a reader per turbine (transport/bus.h)
  bo.network = o.network;
  bo.peers = o.peers;
  bo.real_time = o.settings.real_time;
  auto bus = transport::make_bus(bo);
  std::optional<transport::lockstep::AttachedBus> attached;
  attached.emplace(signals, bus.get());

  auto reap = [&](bool block_until, Clock::time_point deadline) {
    for (;;) {
      bool running = false;
      for (auto& c : out.children) {
        if (c.pid <= 0 || !c.exit.empty()) continue;
        int status = 0;
        // The child's peak resident set comes with its exit status (ru_maxrss, KiB: its VmHWM),
        // so the watchdog never reads /proc: a hundred children's status files every 50 ms
        // cost the recorder about 1 ms of CPU per 100-turbine step (bench/README.md).
        struct rusage usage {};
        const pid_t r = ::wait4(c.pid, &status, WNOHANG, &usage);
        if (r == c.pid) {
          c.exit = describe_status(status);
          c.peak_rss_kib = usage.ru_maxrss;
        } else {
          running = true;
        }
      }
      if (!running || !block_until || Clock::now() >= deadline) return running;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  };
  auto signal_all = [&](int sig) {
    for (auto& c : out.children)
      if (c.pid > 0 && c.exit.empty()) ::kill(c.pid, sig);
  };

  std::string agent_announce_to;  // the same list for every agent
  for (int i : slots.agent_announce_to())
    agent_announce_to += (agent_announce_to.empty() ? "" : ",") + std::to_string(i);
  long current_step = 0;
  try {
    for (auto& c : wanted) {
      if (is_external(c)) continue;
      std::vector<std::string> args = common(c.vendor);
      std::string exe = c.role == Role::kPlant            ? "farm_plant"
                        : c.role == Role::kFarmController ? "farm_controller"
                                                          : "turbine_agent";
      if (c.participant_index != transport::kAutoParticipantIndex) {
        args.push_back("--participant-index");
        args.push_back(std::to_string(c.participant_index));
        if (c.role == Role::kAgent) {
          args.push_back("--announce-to");
          args.push_back(agent_announce_to);
        }
      }
      if (c.role == Role::kAgent) {
        args.push_back("--turbine-id");
        args.push_back(std::to_string(c.turbine_id));
        if (auto it = o.agent_crash_at_step.find(c.turbine_id); it != o.agent_crash_at_step.end()) {
          args.push_back("--crash-at-step");
          args.push_back(std::to_string(it->second));
        }
        if (o.agent_abort_when_leaving.count(c.turbine_id)) args.push_back("--abort-when-leaving");
      }
      const fs::path path = o.service_dir / exe;
      if (!fs::exists(path))
        throw std::runtime_error("service executable not found: " + path.string() +
                                 " (build the project, or set FARM_SERVICE_DIR)");
      c.log = o.log_dir / (c.name + ".log");
      c.pid = spawn(path, args, c.log);
      out.children.push_back(c);
    }
  } catch (...) {
    signal_all(SIGKILL);
    reap(true, Clock::now() + std::chrono::seconds(10));
    throw;
  }

  transport::lockstep::Identity identity{Role::kRecorder, 0, out.run_id, scenario_hash(s),
                                         "recorder"};
  std::optional<transport::lockstep::Participant> participant;
  std::set<int> tolerated;  // real time: agents and the farm controller may be lost
  // Where a message says a child's log is (LaunchOptions::reported_log_dir).
  auto reported_log = [&](const ChildProcess& c) {
    return (o.reported_log_dir.empty() ? c.log : o.reported_log_dir / c.log.filename()).string();
  };
  try {
    participant.emplace(*bus, identity, signals ? &signals->requested() : nullptr);
    participant->set_watchdog([&] {
      reap(false, Clock::now());
      for (const auto& c : out.children) {
        if (c.exit.empty() || tolerated.count(c.pid)) continue;
        if (o.settings.real_time && c.role != Role::kPlant) {
          spdlog::warn(
              "farmsim: {} (pid {}) ended with {} at step {}; real-time mode: the run goes "
              "on without it (its log: {})",
              c.name, c.pid, c.exit, current_step, reported_log(c));
          tolerated.insert(c.pid);
          continue;
        }
        throw transport::lockstep::RunAborted(
            transport::StopReason::kFailed,
            (c.role == Role::kAgent ? "agent of turbine " + std::to_string(c.turbine_id)
                                    : std::string(transport::lockstep::role_name(c.role))) +
                " (pid " + std::to_string(c.pid) + ") ended with " + c.exit + " at step " +
                std::to_string(current_step) + "; its log: " + reported_log(c),
            current_step);
      }
    });
    out.run = run_recorder_service(*participant, s, o.settings, [&](long k, long n) {
      current_step = k + 1;
      if (progress) progress(k, n);
    });
  } catch (...) {  // not a failed run (that returns) but an error here: no child outlives it
    signal_all(SIGTERM);
    if (reap(true, Clock::now() + std::chrono::seconds(5))) {
      signal_all(SIGKILL);
      reap(true, Clock::now() + std::chrono::seconds(10));
    }
    throw;  // `attached` detaches the signals before the bus goes
  }
  // The recorder leaves the DDS domain as soon as every service has the Stop (a reliable sample
  // is resent only while its writer exists), not once they have all exited. The services leave
  // as they take the Stop, so it still sees them go while it waits here. (Debian's Fast DDS
  // 2.9.1 can abort a process there, when a remote participant's lease timer fires while it is
  // removed: lock-step runs announce an hour's lease, so that none comes due; real-time runs keep
  // the vendors' default; transport/detail/qos.h.) A reader of a process that is gone stays
  // matched until its lease ends and never acknowledges, so a failed run waits less.
  const auto ack_wait = out.run.complete ? std::chrono::seconds(10) : std::chrono::seconds(2);
  out.stop_acknowledged = bus->wait_acknowledged(transport::Topic::kStop, ack_wait);
  if (!out.stop_acknowledged)
    spdlog::warn("farmsim: the Stop was not acknowledged by every service within {} s",
                 ack_wait.count());
  attached.reset();
  participant.reset();
  bus.reset();

  // Every child ends: after the Stop they leave by themselves; stragglers are terminated.
  const auto grace = std::chrono::seconds(out.run.complete ? 30 : 10);
  if (reap(true, Clock::now() + grace)) {
    spdlog::warn("farmsim: {} still running {} s after the Stop, sending SIGTERM", "some services",
                 grace.count());
    signal_all(SIGTERM);
    if (reap(true, Clock::now() + std::chrono::seconds(5))) {
      signal_all(SIGKILL);
      reap(true, Clock::now() + std::chrono::seconds(10));
    }
  }
  return out;
}

}  // namespace farm::sim
