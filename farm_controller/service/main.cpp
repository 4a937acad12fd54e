// farm_controller: the farm controller's service executable (run `farm_controller --help`).
#include <optional>

#include "farm_controller/service/farm_controller_service.h"
#include "scenario/farm_references.h"
#include "transport/service/service_runtime.h"

int main(int argc, char** argv) {
  using namespace farm;
  transport::service::ServiceRuntime runtime(
      transport::Role::kFarmController,
      "farm_controller: the farm controller of a lock-step co-simulation over DDS. Reads "
      "every TurbineStatus, publishes each turbine's FarmReference (power reference and "
      "thrust limit) every M steps and the FarmStatus, and (lock-step) every step's "
      "statuses to the recorder in StatusRecord blocks.");
  if (const auto rc = runtime.parse(argc, argv)) return *rc;
  std::optional<sim::FarmScenario> scenario;
  return runtime.run([&] {
    scenario.emplace(sim::load_farm_scenario(runtime.scenario_file()));
    // The farm controller writes every turbine's references.
    return transport::service::ServicePlan{
        sim::scenario_hash(*scenario), sim::turbine_ids(*scenario),
        [&](transport::lockstep::Participant& p) {
          sim::run_farm_controller_service(p, *scenario, runtime.settings());
        }};
  });
}
