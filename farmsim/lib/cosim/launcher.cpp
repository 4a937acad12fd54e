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
#include <memory>
#include <optional>
#include <stdexcept>
#include <thread>

#include "core/config/config_error.h"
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

// fork + exec with the child's output in `log`, tied to this process's life, `nice` below this
// process's CPU priority.
int spawn(const fs::path& exe, const std::vector<std::string>& args, const fs::path& log,
          int nice) {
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
    // Lowering one's own priority needs no privilege; nice(2) cannot fail for it.
    if (nice > 0) {
      [[maybe_unused]] const int now = ::nice(nice);
    }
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

std::set<std::string> vendors_of(const LaunchOptions& o, std::size_t turbines) {
  // Process indices as plan_children gives them: recorder 0, plant 1, agents 2.., farm controller.
  std::set<std::string> vendors = {vendor_for(o, Role::kRecorder, 0),
                                   vendor_for(o, Role::kPlant, 1),
                                   vendor_for(o, Role::kFarmController, 2 + turbines)};
  for (std::size_t i = 0; i < turbines; ++i) vendors.insert(vendor_for(o, Role::kAgent, 2 + i));
  return vendors;
}

}  // namespace

bool mixes_vendors(const LaunchOptions& o, std::size_t turbines) {
  return vendors_of(o, turbines).size() > 1;
}

bool uses_vendor(const LaunchOptions& o, std::size_t turbines, const std::string& vendor) {
  return vendors_of(o, turbines).count(vendor) > 0;
}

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

namespace {

// One `farmsim run --transport dds`: launch_and_record's stages, in the order run() calls them.
class Launcher {
 public:
  Launcher(const FarmScenario& s, const fs::path& file, const LaunchOptions& o,
           const std::function<void(long, long)>& progress,
           transport::lockstep::ShutdownSignals* signals)
      : s_(s), file_(file), o_(o), progress_(progress), signals_(signals), ids_(turbine_ids(s)) {}

  LaunchResult run() {
    check_options();
    check_security();
    slots_ = participant_slots(ids_.size(), o_.settings.observers);
    lease_domain();
    plan_children();
    open_recorder_bus();
    start_children();
    record();
    leave_domain();
    end_children();
    return std::move(out_);
  }

 private:
  void check_options() const {
    check_vendor(o_.vendor, "--dds");
    if (o_.agent_nice && (*o_.agent_nice < 0 || *o_.agent_nice > 19))
      throw std::invalid_argument("--agent-nice: expected 0..19, got " +
                                  std::to_string(*o_.agent_nice));
    for (const auto* v :
         {&o_.plant_vendor, &o_.agents_vendor, &o_.farm_controller_vendor, &o_.recorder_vendor})
      if (*v && **v == "mixed")
        throw std::invalid_argument("a per-role vendor is fast or cyclone, not mixed");
      else if (*v)
        check_vendor(**v, "per-role vendor");
  }

  // Every participant's security files, before anything starts (a child refused by its own
  // check would fail the run only once the others are up).
  void check_security() {
    if (!o_.security_dir) return;
    // Only the participants started here: an external one (--external) runs elsewhere with its
    // own files and checks them itself; this host may hold no others' keys.
    std::vector<std::string> names = {"recorder"};
    if (o_.external.count("plant") == 0) names.push_back("plant");
    if (o_.external.count("farm_controller") == 0) names.push_back("farm_controller");
    for (const auto id : ids_)
      if (o_.external.count("agents") == 0 && o_.external.count("agent:" + std::to_string(id)) == 0)
        names.push_back("agent_" + std::to_string(id));
    for (const auto& n : names)
      transport::check_security_files(transport::security_files(*o_.security_dir, n));
    const fs::path governance = transport::security_files(*o_.security_dir, "recorder").governance;
    if (mixes_vendors(o_, ids_.size())) transport::check_governance_for_mixed_vendors(governance);
    if (!o_.agent_nice && uses_vendor(o_, ids_.size(), "fast") &&
        transport::rtps_protection_kind(governance) != "NONE")
      agent_nice_ = 0;
  }

  // The domain given, or one leased for the run; the run id; the recorder's vendor; the logs.
  void lease_domain() {
    if (o_.domain_id) {
      out_.domain_id = *o_.domain_id;
    } else {
      lease_.emplace(transport::DomainLease::acquire(transport::kRunDomainFirst,
                                                     transport::kRunDomainLast, ::getpid()));
      out_.domain_id = lease_->id();
    }
    out_.run_id =
        o_.run_id.empty() ? s_.name.substr(0, 40) + "-" + std::to_string(::getpid()) : o_.run_id;
    out_.recorder_vendor = vendor_for(o_, Role::kRecorder, 0);
    fs::create_directories(o_.log_dir);
  }

  // The options every service gets.
  std::vector<std::string> common_arguments(const std::string& vendor) const {
    std::vector<std::string> a = {
        "--scenario",
        fs::absolute(file_).string(),
        "--dds",
        vendor,
        "--domain",
        std::to_string(out_.domain_id),
        "--participants-per-host",
        std::to_string(slots_.participants_per_host),
        "--run-id",
        out_.run_id,
        "--observers",
        std::to_string(o_.settings.observers),
        "--start-timeout-s",
        std::to_string(std::chrono::duration<double>(o_.settings.start_timeout).count()),
        "--step-timeout-s",
        std::to_string(std::chrono::duration<double>(o_.settings.step_timeout).count())};
    if (!o_.peers.empty()) {
      std::string list;
      for (const auto& p : o_.peers) list += (list.empty() ? "" : ",") + p;
      a.push_back("--peers");
      a.push_back(list);
    }
    if (o_.settings.real_time) a.push_back("--real-time");
    if (o_.security_dir) {
      a.push_back("--secure");
      a.push_back("--security");
      a.push_back(fs::absolute(*o_.security_dir).string());
    }
    return a;
  }

  void add_child(Role role, std::uint16_t id, std::string name, std::size_t index) {
    ChildProcess c;
    c.role = role;
    c.turbine_id = id;
    c.name = std::move(name);
    c.vendor = vendor_for(o_, role, index);
    wanted_.push_back(c);
  }

  // The children, in process order: plant, agents, farm controller (the recorder is index 0).
  void plan_children() {
    add_child(Role::kPlant, 0, "plant", 1);
    for (std::size_t i = 0; i < ids_.size(); ++i)
      add_child(Role::kAgent, ids_[i], "agent_" + std::to_string(ids_[i]), 2 + i);
    add_child(Role::kFarmController, 0, "farm_controller", 2 + ids_.size());
    // Fixed participant indices and hub-only announcements (ParticipantSlots) when this
    // launcher starts every process of the run: a process started elsewhere takes the lowest
    // free index, and with several of them that could be one of the slots before its child
    // binds it.
    fixed_slots_ = o_.external.empty() && o_.network != transport::Network::kMulticast;
    if (fixed_slots_) {
      std::size_t agents = 0;
      for (auto& c : wanted_) {
        c.participant_index = c.role == Role::kPlant            ? slots_.plant()
                              : c.role == Role::kFarmController ? slots_.farm_controller()
                                                                : slots_.agent(agents++);
      }
    }
  }

  bool is_external(const ChildProcess& c) const {
    if (c.role == Role::kPlant) return o_.external.count("plant") > 0;
    if (c.role == Role::kFarmController) return o_.external.count("farm_controller") > 0;
    return o_.external.count("agents") > 0 ||
           o_.external.count("agent:" + std::to_string(c.turbine_id)) > 0;
  }

  // The recorder's participant exists before any child, so the children find it at once.
  void open_recorder_bus() {
    transport::BusOptions bo;
    bo.vendor = transport::parse_vendor(out_.recorder_vendor);
    bo.domain_id = out_.domain_id;
    bo.participants_per_host = slots_.participants_per_host;
    bo.participant_name = "recorder";
    if (fixed_slots_) bo.participant_index = out_.recorder_participant_index = slots_.recorder();
    bo.turbines = ids_;  // per-turbine routing: a reader per turbine (transport/bus.h)
    bo.network = o_.network;
    bo.peers = o_.peers;
    bo.real_time = o_.settings.real_time;
    if (o_.security_dir) bo.security = transport::security_files(*o_.security_dir, "recorder");
    bus_ = transport::make_bus(bo);
    attached_.emplace(signals_, bus_.get());
  }

  // Reaps the children that have exited; returns whether any still runs. With `block_until`,
  // waits until none does or the deadline.
  bool reap(bool block_until, Clock::time_point deadline) {
    for (;;) {
      bool running = false;
      for (auto& c : out_.children) {
        if (c.pid <= 0 || !c.exit.empty()) continue;
        int status = 0;
        // The child's peak resident set comes with its exit status (ru_maxrss, KiB: its VmHWM),
        // so the watchdog never reads /proc, which for a hundred children every 50 ms would
        // cost the recorder about 1 ms of CPU per 100-turbine step.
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
  }

  void signal_all(int sig) {
    for (auto& c : out_.children)
      if (c.pid > 0 && c.exit.empty()) ::kill(c.pid, sig);
  }

  // SIGTERM, then SIGKILL for any that is still there after 5 s.
  void terminate_all() {
    signal_all(SIGTERM);
    if (reap(true, Clock::now() + std::chrono::seconds(5))) {
      signal_all(SIGKILL);
      reap(true, Clock::now() + std::chrono::seconds(10));
    }
  }

  std::vector<std::string> arguments_of(const ChildProcess& c,
                                        const std::string& agent_announce_to) const {
    std::vector<std::string> args = common_arguments(c.vendor);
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
      if (auto it = o_.agent_crash_at_step.find(c.turbine_id); it != o_.agent_crash_at_step.end()) {
        args.push_back("--crash-at-step");
        args.push_back(std::to_string(it->second));
      }
      if (o_.agent_abort_when_leaving.count(c.turbine_id)) args.push_back("--abort-when-leaving");
    }
    return args;
  }

  void start_children() {
    std::string agent_announce_to;  // the same list for every agent
    for (int i : slots_.agent_announce_to())
      agent_announce_to += (agent_announce_to.empty() ? "" : ",") + std::to_string(i);
    try {
      for (auto& c : wanted_) {
        if (is_external(c)) continue;
        const std::vector<std::string> args = arguments_of(c, agent_announce_to);
        const std::string exe = c.role == Role::kPlant            ? "farm_plant"
                                : c.role == Role::kFarmController ? "farm_controller"
                                                                  : "turbine_agent";
        const fs::path path = o_.service_dir / exe;
        if (!fs::exists(path))
          throw std::runtime_error("service executable not found: " + path.string() +
                                   " (build the project, or set FARM_SERVICE_DIR)");
        c.log = o_.log_dir / (c.name + ".log");
        c.pid = spawn(path, args, c.log, c.role == Role::kAgent ? agent_nice_ : 0);
        out_.children.push_back(c);
      }
    } catch (...) {
      signal_all(SIGKILL);
      reap(true, Clock::now() + std::chrono::seconds(10));
      throw;
    }
  }

  // Where a message says a child's log is (LaunchOptions::reported_log_dir).
  std::string reported_log(const ChildProcess& c) const {
    return (o_.reported_log_dir.empty() ? c.log : o_.reported_log_dir / c.log.filename()).string();
  }

  // The recorder's watchdog: a child that ended fails the run, naming it, its exit and its log
  // (real time: an agent or the farm controller is survived).
  void check_children() {
    reap(false, Clock::now());
    for (const auto& c : out_.children) {
      if (c.exit.empty() || tolerated_.count(c.pid)) continue;
      if (o_.settings.real_time && c.role != Role::kPlant) {
        spdlog::warn(
            "farmsim: {} (pid {}) ended with {} at step {}; real-time mode: the run goes "
            "on without it (its log: {})",
            c.name, c.pid, c.exit, current_step_, reported_log(c));
        tolerated_.insert(c.pid);
        continue;
      }
      throw transport::lockstep::RunAborted(
          transport::StopReason::kFailed,
          (c.role == Role::kAgent ? "agent of turbine " + std::to_string(c.turbine_id)
                                  : std::string(transport::lockstep::role_name(c.role))) +
              " (pid " + std::to_string(c.pid) + ") ended with " + c.exit + " at step " +
              std::to_string(current_step_) + "; its log: " + reported_log(c),
          current_step_);
    }
  }

  void record() {
    const transport::lockstep::Identity identity{Role::kRecorder, 0, out_.run_id, scenario_hash(s_),
                                                 "recorder"};
    try {
      participant_.emplace(*bus_, identity, signals_ ? &signals_->requested() : nullptr);
      participant_->set_watchdog([this] { check_children(); });
      out_.run = run_recorder_service(
          *participant_, s_, o_.settings,
          [this](long k, long n) {
            current_step_ = k + 1;
            if (progress_) progress_(k, n);
          },
          o_.series);
    } catch (...) {  // not a failed run (that returns) but an error here: no child outlives it
      terminate_all();
      throw;  // `attached_` detaches the signals before the bus goes
    }
  }

  // The recorder leaves the DDS domain as soon as every service has the Stop (a reliable sample
  // is resent only while its writer exists), not once they have all exited. The services leave
  // as they take the Stop, so it still sees them go while it waits here. (Lock-step runs
  // announce an hour's participant lease, so that no lease timer comes due while a hundred
  // participants leave; docs/protocol.md.) A reader of a process that is gone stays matched
  // until its lease ends and never acknowledges, so a failed run waits less.
  void leave_domain() {
    const auto ack_wait = out_.run.complete ? std::chrono::seconds(10) : std::chrono::seconds(2);
    out_.stop_acknowledged = bus_->wait_acknowledged(transport::Topic::kStop, ack_wait);
    if (!out_.stop_acknowledged)
      spdlog::warn("farmsim: the Stop was not acknowledged by every service within {} s",
                   ack_wait.count());
    attached_.reset();
    participant_.reset();
    bus_.reset();
  }

  // Every child ends: after the Stop they leave by themselves; stragglers are terminated.
  void end_children() {
    const auto grace = std::chrono::seconds(out_.run.complete ? 30 : 10);
    if (reap(true, Clock::now() + grace)) {
      spdlog::warn("farmsim: {} still running {} s after the Stop, sending SIGTERM",
                   "some services", grace.count());
      terminate_all();
    }
  }

  const FarmScenario& s_;
  const fs::path& file_;
  const LaunchOptions& o_;
  const std::function<void(long, long)>& progress_;
  transport::lockstep::ShutdownSignals* signals_;
  const std::vector<std::uint16_t> ids_;
  // The agents' nice increment (LaunchOptions::agent_nice; check_security may keep it 0).
  int agent_nice_ = o_.agent_nice.value_or(kDefaultAgentNice);
  ParticipantSlots slots_;
  bool fixed_slots_ = false;
  // Destroyed in reverse: the participant, then the signals detached, then the bus, the lease
  // last (once every child has been reaped).
  std::optional<transport::DomainLease> lease_;
  LaunchResult out_;
  std::vector<ChildProcess> wanted_;
  std::unique_ptr<transport::Bus> bus_;
  std::optional<transport::lockstep::AttachedBus> attached_;
  std::optional<transport::lockstep::Participant> participant_;
  std::set<int> tolerated_;  // real time: agents and the farm controller may be lost
  long current_step_ = 0;
};

}  // namespace

LaunchResult launch_and_record(const FarmScenario& s, const fs::path& file, const LaunchOptions& o,
                               const std::function<void(long, long)>& progress,
                               transport::lockstep::ShutdownSignals* signals) {
  return Launcher(s, file, o, progress, signals).run();
}

}  // namespace farm::sim
