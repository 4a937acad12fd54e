// farm_plant: the plant's service executable (run `farm_plant --help`).
#include <optional>

#include "plant/service/plant_service.h"
#include "scenario/farm_references.h"
#include "transport/service/service_runtime.h"

int main(int argc, char** argv) {
  using namespace farm;
  transport::service::ServiceRuntime runtime(
      transport::Role::kPlant,
      "farm_plant: the plant of a lock-step farm co-simulation over DDS (wind, wakes, every "
      "turbine's dynamics). Publishes TurbineMeasurement, TurbineTrim, and PlantRecord "
      "(lock-step) or PlantTruth (real time); integrates each step once every turbine's "
      "TurbineCommand is in.");
  if (const auto rc = runtime.parse(argc, argv)) return *rc;
  std::optional<sim::FarmScenario> scenario;
  return runtime.run([&] {
    scenario.emplace(sim::load_farm_scenario(runtime.scenario_file()));
    // The plant writes every turbine's measurements and trims.
    return transport::service::ServicePlan{
        sim::scenario_hash(*scenario), sim::turbine_ids(*scenario),
        [&](transport::lockstep::Participant& p) {
          sim::run_plant_service(p, *scenario, runtime.settings());
        }};
  });
}
