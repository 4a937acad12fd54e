#pragma once
// ServiceSettings: how a co-simulation service process runs, whatever its role (timeouts,
// observers, mode, fault injection). The service runtime fills it from the command line; the
// launcher and the benchmarks fill it directly.
#include <chrono>

namespace farm::transport::service {

struct ServiceSettings {
  std::chrono::nanoseconds start_timeout = std::chrono::seconds(120);
  std::chrono::nanoseconds step_timeout = std::chrono::seconds(30);
  int observers = 0;  // extra TurbineStatus subscribers (role OBSERVER) the run waits for
  // Fault injection for tests: an agent kills itself (SIGKILL) before computing this step.
  long crash_at_step = -1;
  // Fault injection for tests: after a completed run, an agent aborts (SIGABRT) instead of
  // deleting its DDS entities, as Debian's Fast DDS 2.9.1 can while participants leave.
  bool abort_when_leaving = false;
  // Real-time mode (each role's real-time loop, docs/protocol.md): steps paced to the wall clock,
  // late inputs held and counted, lost participants survived (the scenario's `real_time:` fault
  // model). Every participant of a run must agree (Start.real_time). step_timeout is then how long
  // an agent or the farm controller waits without a sign of the plant before it leaves.
  bool real_time = false;
};

// How long a bystander of a silent agent waits: a quarter longer than the plant and the farm
// controller wait for the agents. A silent agent holds back the plant's next measurement from
// every agent, and the plant's and the farm controller's records from the recorder; the plant and
// the farm controller know which agent they are missing, so they must be the ones that name it
// (their Stop then ends the bystanders' waits with that name).
inline std::chrono::nanoseconds bystander_step_timeout(std::chrono::nanoseconds step_timeout) {
  return step_timeout + step_timeout / 4;
}

}  // namespace farm::transport::service
