#pragma once
// Launcher: `farmsim run SCENARIO --transport dds` — starts the plant, one agent per turbine and
// the farm controller as child processes on this host (each its own DDS participant), records
// and conducts the run in this process, and makes sure every child ends: on completion they
// leave after the Stop; on a failure, a timeout or Ctrl-C the Stop ends them, and any that is
// still there after a grace period is sent SIGTERM, then SIGKILL. Children are also tied to this
// process (PR_SET_PDEATHSIG), so none outlives it even if it is killed.
//
// Each child's log goes to LOG_DIR/<name>.log. A child that exits during the run fails the run at
// once, naming it and the step. The domain id is leased for the run (domain_lease.h) unless
// given, so concurrent runs never see each other.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "recorder/service/recorder_service.h"
#include "scenario/farm_scenario.h"
#include "transport/bus.h"
#include "transport/service/service_settings.h"

namespace farm::sim {

// farmsim run's start timeout when none is given: 120 s, or 4 s per turbine above 30 turbines.
// The join grows with the farm (every agent matches the hubs' per-turbine endpoints), and a
// large farm over Fast DDS on 2 shared cores can take tens of seconds to join (bench/README.md).
inline std::chrono::nanoseconds default_start_timeout(std::size_t turbines) {
  return std::chrono::seconds(std::max<long>(120, 4 * static_cast<long>(turbines)));
}

// The agents' nice increment by default (LaunchOptions::agent_nice).
inline constexpr int kDefaultAgentNice = 10;

struct LaunchOptions {
  // "fast" | "cyclone" | "mixed" (alternate between processes: recorder, plant, agents in turbine
  // order, farm controller, starting with Cyclone); the per-role vendors override it.
  std::string vendor = "cyclone";
  std::optional<std::string> plant_vendor, agents_vendor, farm_controller_vendor, recorder_vendor;
  std::optional<int> domain_id;  // leased from the run range when empty
  // How much lower than the launcher's the agents' CPU priority is (the nice(2) increment,
  // 0..19). The plant, the farm controller and the recorder (this process) each
  // serve every agent, and when the agents outnumber the cores they must get the CPU first: at
  // equal priority a hundred agents starve them, their sockets overflow, and discovery and the
  // DDS Security handshakes resend for long (bench/README.md, "Co-simulation scaling"). Unset:
  // kDefaultAgentNice, except in a secured run where a Fast DDS process protects each RTPS
  // message: Fast DDS 2.9.1 can then abort on a message that nearly fills its maximum size, and
  // with the agents lowered it did so more often (docs/security.md, "Vendors"), so they keep
  // the hubs' priority.
  std::optional<int> agent_nice;
  // DDS discovery of every process of the run (the children get the same): loopback (default),
  // peers (unicast to `peers`, e.g. other hosts or network namespaces) or multicast.
  transport::Network network = transport::Network::kLoopback;
  std::vector<std::string> peers;
  std::string run_id;  // generated when empty
  ServiceSettings settings;
  // Participants this launcher does not start (they are started elsewhere, e.g. in a container
  // or a debugger): "plant", "farm_controller", "agent:N", "agents".
  std::set<std::string> external;
  // Fault injection (tests): turbine id -> the step at which its agent kills itself (SIGKILL).
  std::map<std::uint16_t, long> agent_crash_at_step;
  // Fault injection (tests): the agents that abort (SIGABRT) when they leave a completed run.
  std::set<std::uint16_t> agent_abort_when_leaving;
  std::filesystem::path log_dir;  // required
  // Where the logs will be once the run is over (farmsim run moves them into the results
  // folder): the messages that name a child's log name it there. Empty: log_dir.
  std::filesystem::path reported_log_dir;
  std::filesystem::path service_dir;  // where farm_plant, turbine_agent, farm_controller are
  // Where the recorder puts the series as it records them: farmsim run writes the CSV files in
  // the run's staging folder (SeriesOutput::to_folder); the default keeps the columns in memory.
  SeriesOutput series = SeriesOutput::in_memory();
  // DDS Security: the folder of `farmsim security init` (transport/security/security_options.h).
  // Every participant's files are checked before anything starts (a bad one is a
  // core::ConfigError naming the participant), and every process gets --secure --security DIR.
  std::optional<std::filesystem::path> security_dir;
};

struct ChildProcess {
  transport::Role role = transport::Role::kPlant;
  std::uint16_t turbine_id = 0;
  std::string name;
  std::string vendor;
  int participant_index = transport::kAutoParticipantIndex;
  int pid = 0;
  std::string exit;       // "exit 0", "signal 9 (Killed)", ...
  long peak_rss_kib = 0;  // its peak resident set (VmHWM), from its exit (0: not reaped)
  std::filesystem::path log;
};

struct LaunchResult {
  RecordedRun run;
  std::string run_id;
  int domain_id = 0;
  std::string recorder_vendor;
  int recorder_participant_index = transport::kAutoParticipantIndex;
  // Every service still matched had acknowledged the run's Stop when the recorder left the DDS
  // domain (it leaves once they have the Stop, not once they have exited; launch_and_record).
  bool stop_acknowledged = false;
  std::vector<ChildProcess> children;
};

// The DDS participant indices (ports) of the processes farmsim run starts on this host, taken
// from the top of the probed range down: recorder participants_per_host - 1, plant - 2, farm
// controller - 3, the agent of the k-th turbine (farm order, from 0) - 4 - k. Below them are the
// indices of participants started elsewhere (observers, the interop client, a monitor: with an
// automatic index they take the lowest free one). An agent announces itself to the three hubs
// and to those indices, never to another agent's (BusOptions::announce_to); the hubs announce
// themselves to every index.
struct ParticipantSlots {
  int participants_per_host = 0;
  std::size_t turbines = 0;
  int recorder() const { return participants_per_host - 1; }
  int plant() const { return participants_per_host - 2; }
  int farm_controller() const { return participants_per_host - 3; }
  int agent(std::size_t k) const { return participants_per_host - 4 - static_cast<int>(k); }
  // Indices 0..outside()-1, below the last agent's, are left to participants started elsewhere.
  int outside() const { return participants_per_host - 3 - static_cast<int>(turbines); }
  std::vector<int> agent_announce_to() const {
    std::vector<int> to = {recorder(), plant(), farm_controller()};
    for (int i = 0; i < outside(); ++i) to.push_back(i);
    return to;
  }
};

// The slots of a run of `turbines` agents and `observers` observers on one host: the probed
// range (participants_per_host) is at least transport::kDefaultParticipantsPerHost and holds
// every process with two indices to spare (up to transport::kMaxParticipantsPerHost: 115
// turbines without observers). Throws std::invalid_argument for a farm too large for one
// host's port block (more than 117 turbines).
ParticipantSlots participant_slots(std::size_t turbines, int observers);

// True if the processes of a run of `turbines` agents (the recorder, the plant, the agents and
// the farm controller, started here or not) are of both vendors under these options: a secured
// run then needs a governance for both (transport::check_governance_for_mixed_vendors).
bool mixes_vendors(const LaunchOptions& options, std::size_t turbines);
// Whether some process of the run (started here or not) runs on this vendor.
bool uses_vendor(const LaunchOptions& options, std::size_t turbines, const std::string& vendor);

// The directory of the running executable (where the services are installed beside farmsim);
// FARM_SERVICE_DIR overrides it.
std::filesystem::path default_service_dir();

// Throws std::invalid_argument for bad options (unknown vendor, a farm too large for one host)
// and std::runtime_error if a service executable is missing or cannot be started.
LaunchResult launch_and_record(const FarmScenario& scenario, const std::filesystem::path& file,
                               const LaunchOptions& options,
                               const std::function<void(long, long)>& progress,
                               transport::lockstep::ShutdownSignals* signals);

}  // namespace farm::sim
