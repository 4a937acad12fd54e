#pragma once
// The plant's service loops: the lock-step loop (every step waits for every agent's command) and
// the real-time loop (steps paced to the wall clock, late commands held, a lost agent's turbine
// under its own controller); docs/protocol.md describes both protocols.
#include "scenario/farm_scenario.h"
#include "transport/lockstep/participant.h"
#include "transport/service/service_settings.h"

namespace farm::sim {

using transport::service::ServiceSettings;

// Throws transport::lockstep::RunAborted when the run ends early (after publishing a Stop if the
// failure was seen here), std::exception for other errors. Runs run_plant_real_time when
// settings.real_time.
void run_plant_service(transport::lockstep::Participant& p, const FarmScenario& s,
                       const ServiceSettings& settings);
void run_plant_real_time(transport::lockstep::Participant& p, const FarmScenario& s,
                         const ServiceSettings& settings);

}  // namespace farm::sim
