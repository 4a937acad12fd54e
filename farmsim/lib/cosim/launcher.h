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
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "farmsim/lib/cosim/services.h"
#include "transport/bus.h"

namespace farm::sim {

struct LaunchOptions {
  // "fast" | "cyclone" | "mixed" (alternate between processes: recorder, plant, agents in turbine
  // order, farm controller, starting with Cyclone); the per-role vendors override it.
  std::string vendor = "cyclone";
  std::optional<std::string> plant_vendor, agents_vendor, farm_controller_vendor, recorder_vendor;
  std::optional<int> domain_id;  // leased from the run range when empty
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
  std::filesystem::path log_dir;      // required
  std::filesystem::path service_dir;  // where farm_plant, turbine_agent, farm_controller are
};

struct ChildProcess {
  transport::Role role = transport::Role::kPlant;
  std::uint16_t turbine_id = 0;
  std::string name;
  std::string vendor;
  int pid = 0;
  std::string exit;       // "exit 0", "signal 9 (Killed)", ...
  long peak_rss_kib = 0;  // VmHWM, sampled while it runs
  std::filesystem::path log;
};

struct LaunchResult {
  RecordedRun run;
  std::string run_id;
  int domain_id = 0;
  std::string recorder_vendor;
  std::vector<ChildProcess> children;
};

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
