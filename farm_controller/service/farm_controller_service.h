#pragma once
// The farm controller's service loops: the lock-step loop (a step runs once every turbine's
// status is in; it relays the scenario's references ahead or dispatches every M steps, and
// forwards the statuses to the recorder) and the real-time loop (dispatch on each turbine's
// latest status, a stale one making the turbine lost); docs/protocol.md describes both.
#include "farm_controller/node/farm_controller_node.h"
#include "scenario/farm_scenario.h"
#include "transport/bus.h"
#include "transport/lockstep/participant.h"
#include "transport/service/service_settings.h"

namespace farm::sim {

using transport::service::ServiceSettings;

// How many steps ahead a farm controller that relays the scenario's references sends them (a
// few: each is one sample per turbine in flight, far below the 256 a writer holds).
inline constexpr long kRelayLeadSteps = 4;
// How many steps of relayed references it sends at once when they change every step (per
// turbine one datagram over Cyclone): the agents' references then cost a datagram every 8 steps.
inline constexpr long kRelayBatchSteps = 8;
// The longest a relayed reference holds for (FarmReference::hold_steps) when the scenario's
// signals keep its values: bounds how far ahead the farm controller evaluates them at once.
inline constexpr long kRelayMaxHoldSteps = 256;

// Throws transport::lockstep::RunAborted when the run ends early, std::exception for other
// errors. Runs run_farm_controller_real_time when settings.real_time.
void run_farm_controller_service(transport::lockstep::Participant& p, const FarmScenario& s,
                                 const ServiceSettings& settings);
void run_farm_controller_real_time(transport::lockstep::Participant& p, const FarmScenario& s,
                                   const ServiceSettings& settings);

// The farm controller's endpoints, join and Start (checked): the same in both modes.
transport::Start join_farm_controller(transport::lockstep::Participant& p, const FarmScenario& s,
                                      const ServiceSettings& settings,
                                      const FarmControllerNode& fc);

}  // namespace farm::sim
