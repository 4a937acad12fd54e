// turbine_agent: the service executable (run `turbine_agent --help`). The lock-step loop is in
// farmsim/lib/cosim/services.cpp; the command line in farmsim/lib/cosim/service_main.h.
#include "farmsim/lib/cosim/service_main.h"

int main(int argc, char** argv) {
  return farm::sim::service_main(argc, argv, farm::transport::Role::kAgent);
}
