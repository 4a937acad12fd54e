#pragma once
// The lock-step loops of the co-simulation's participants, each the bus wiring of one node
// (farmsim/lib/nodes/): the plant, one turbine agent, the farm controller, and the recorder that
// also conducts the run (roster, Start, Stop). The service executables (plant/service,
// turbine_agent/service, farm_controller/service) and `farmsim run --transport dds` call them;
// tests run them in threads over one in-process bus.
//
// Data flow of step k (t_k = k dt), every edge a DDS topic stamped with k:
//   plant   --TurbineMeasurement(k)-->                     agent i
//   agent i --TurbineCommand(k)-->                         plant
//   agent i --TurbineStatus(k)-->                          farm controller, recorder
//   plant, once it has every command of step k: integrates to k + 1, publishes the
//           measurements of k + 1, then --PlantRecord(k)--> recorder (step k's measurements,
//           truths and applied commands, six turbines a sample)
//   farm controller, at k % M == 0 --FarmReference(effective k + 1)--> agents,
//           --FarmStatus(k)--> recorder; relaying the scenario's references (M = 1) it sends
//           them at least kRelayLeadSteps early instead, each held for as long as the
//           signals keep its values (FarmReference::hold_steps, at most kRelayMaxHoldSteps;
//           an agent needs a reference only at a step its reference in force no longer holds)
// At the start the plant publishes each turbine's TurbineTrim and the farm controller the
// references effective at step 0. Each participant waits for its complete input set of a step
// (StepInbox), so the results do not depend on scheduling, load or vendor; over DDS the step runs
// on the receive thread where its last input arrives (Participant::run_steps). Real-time mode
// (real_time_services.cpp) differs: there the recorder reads each sender's Measurement,
// PlantTruth and Command itself, to list whose were late.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "farmsim/lib/farm_scenario.h"
#include "farmsim/lib/farm_simulation.h"
#include "transport/lockstep/participant.h"

namespace farm::sim {

// How many steps ahead a farm controller that relays the scenario's references sends them (a
// few: each is one sample per turbine in flight, far below the 256 a writer holds).
inline constexpr long kRelayLeadSteps = 4;
// How many steps of relayed references it sends at once when they change every step (per
// turbine one datagram over Cyclone): the agents' references then cost a datagram every 8 steps.
inline constexpr long kRelayBatchSteps = 8;
// The longest a relayed reference holds for (FarmReference::hold_steps) when the scenario's
// signals keep its values: bounds how far ahead the farm controller evaluates them at once.
inline constexpr long kRelayMaxHoldSteps = 256;

// farmsim run's start timeout when none is given: 120 s, or 4 s per turbine above 30 turbines.
// Discovery grows with participants x endpoints: a 100-turbine farm joined in 96 to 138 s on 2
// cores (bench/README.md), more than 120 s.
inline std::chrono::nanoseconds default_start_timeout(std::size_t turbines) {
  return std::chrono::seconds(std::max<long>(120, 4 * static_cast<long>(turbines)));
}

// How long a bystander of a silent agent waits: a quarter longer than the plant and the farm
// controller wait for the agents. A silent agent holds back the plant's next measurement from
// every agent, and the plant's and the farm controller's records from the recorder; the plant and
// the farm controller know which agent they are missing, so they must be the ones that name it
// (their Stop then ends the bystanders' waits with that name).
inline std::chrono::nanoseconds bystander_step_timeout(std::chrono::nanoseconds step_timeout) {
  return step_timeout + step_timeout / 4;
}

struct ServiceSettings {
  std::chrono::nanoseconds start_timeout = std::chrono::seconds(120);
  std::chrono::nanoseconds step_timeout = std::chrono::seconds(30);
  int observers = 0;  // extra TurbineStatus subscribers (role OBSERVER) the run waits for
  // Fault injection for tests: an agent kills itself (SIGKILL) before computing this step.
  long crash_at_step = -1;
  // Fault injection for tests: after a completed run, an agent aborts (SIGABRT) instead of
  // deleting its DDS entities, as Debian's Fast DDS 2.9.1 can while participants leave.
  bool abort_when_leaving = false;
  // Real-time mode (real_time_services.cpp): steps paced to the wall clock, late inputs held and
  // counted, lost participants survived (the scenario's `real_time:` fault model). Every
  // participant of a run must agree (Start.real_time). step_timeout is then how long an agent or
  // the farm controller waits without a sign of the plant before it leaves.
  bool real_time = false;
};

// Throws transport::lockstep::RunAborted when the run ends early (after publishing a Stop if the
// failure was seen here), std::exception for other errors.
void run_plant_service(transport::lockstep::Participant& p, const FarmScenario& s,
                       const ServiceSettings& settings);
void run_agent_service(transport::lockstep::Participant& p, const FarmScenario& s,
                       const ServiceSettings& settings);
void run_farm_controller_service(transport::lockstep::Participant& p, const FarmScenario& s,
                                 const ServiceSettings& settings);

// The real-time loops (real_time_services.cpp); the functions above call them when
// settings.real_time.
void run_plant_real_time(transport::lockstep::Participant& p, const FarmScenario& s,
                         const ServiceSettings& settings);
void run_agent_real_time(transport::lockstep::Participant& p, const FarmScenario& s,
                         const ServiceSettings& settings);
void run_farm_controller_real_time(transport::lockstep::Participant& p, const FarmScenario& s,
                                   const ServiceSettings& settings);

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

// The recorder and conductor: waits for the roster (plant, every agent, farm controller,
// `observers` observers), publishes Start, records every step, collects the reports and
// publishes Stop. Never throws for a failed run: the RecordedRun says what happened, with the
// series recorded so far. `progress(k, steps)` after every recorded step.
RecordedRun run_recorder_service(transport::lockstep::Participant& p, const FarmScenario& s,
                                 const ServiceSettings& settings,
                                 const std::function<void(long, long)>& progress = {});

// The scenario hash every participant announces (XXH3 of the scenario text).
std::uint64_t scenario_hash(const FarmScenario& s);
// Turbine ids in farm order.
std::vector<std::uint16_t> turbine_ids(const FarmScenario& s);

}  // namespace farm::sim
