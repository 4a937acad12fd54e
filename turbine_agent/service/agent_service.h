#pragma once
// A turbine agent's service loops: the lock-step loop (a step runs once its measurement, and its
// reference where one is due, are in) and the real-time loop (a command for every measurement,
// the controller restarted from the plant's trim after a local-control spell);
// docs/protocol.md describes both protocols.
#include "scenario/farm_scenario.h"
#include "transport/bus.h"
#include "transport/lockstep/participant.h"
#include "transport/service/service_settings.h"

namespace farm::sim {

using transport::service::ServiceSettings;

// The agent of turbine p.identity().turbine_id. Throws transport::lockstep::RunAborted when the
// run ends early, std::exception for other errors. Runs run_agent_real_time when
// settings.real_time.
void run_agent_service(transport::lockstep::Participant& p, const FarmScenario& s,
                       const ServiceSettings& settings);
void run_agent_real_time(transport::lockstep::Participant& p, const FarmScenario& s,
                         const ServiceSettings& settings);

// An agent's endpoints, join and Start (checked): the same in both modes.
transport::Start join_agent(transport::lockstep::Participant& p, const FarmScenario& s,
                            const ServiceSettings& settings);

}  // namespace farm::sim
