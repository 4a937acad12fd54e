#pragma once
// The command line shared by the co-simulation services (farm_plant, turbine_agent,
// farm_controller): every option can also come from a config file (--config FILE, TOML/INI
// with the options' long names as keys) and the DDS ones from the environment
// (FARM_DDS_VENDOR, FARM_DDS_DOMAIN, FARM_RUN_ID). SIGINT and SIGTERM end a run cleanly: the
// process stops waiting, announces it is leaving, deletes its DDS entities and exits 130.
//
// Exit codes: 0 run completed; 1 run failed or aborted (a Stop, a timeout); 2 bad configuration
// or command line; 130 interrupted.
#include "transport/bus.h"

namespace farm::sim {

int service_main(int argc, char** argv, transport::Role role);

}  // namespace farm::sim
