#pragma once
// Checks and messages shared by the lock-step and real-time loops (services.cpp,
// real_time_services.cpp).
#include <cstdint>
#include <string>
#include <vector>

#include "farmsim/lib/cosim/services.h"
#include "farmsim/lib/farm_scenario.h"
#include "farmsim/lib/nodes/farm_controller_node.h"
#include "transport/lockstep/participant.h"

namespace farm::sim {

// "1, 2, 3" (the first eight, then "and N more").
std::string id_list(const std::vector<std::uint16_t>& ids);

// The Start must describe the run this participant loaded (steps, turbines, dt, reference
// period, mode); otherwise it publishes a Stop and throws RunAborted.
void check_start(transport::lockstep::Participant& p, const transport::Start& start,
                 const FarmScenario& s, long period_steps, bool real_time);

// The farm controller's endpoints, join and Start (checked): the same in both modes.
transport::Start join_farm_controller(transport::lockstep::Participant& p, const FarmScenario& s,
                                      const ServiceSettings& st, const FarmControllerNode& fc);

// An agent's endpoints, join and Start (checked): the same in both modes.
transport::Start join_agent(transport::lockstep::Participant& p, const FarmScenario& s,
                            const ServiceSettings& st, long period_steps);

}  // namespace farm::sim
