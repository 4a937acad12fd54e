// turbine_agent: one turbine agent's service executable (run `turbine_agent --help`).
#include <optional>
#include <string>

#include "core/config/config_error.h"
#include "scenario/farm_references.h"
#include "transport/service/service_runtime.h"
#include "turbine_agent/service/agent_service.h"

int main(int argc, char** argv) {
  using namespace farm;
  transport::service::ServiceRuntime runtime(
      transport::Role::kAgent,
      "turbine_agent: one turbine's controller in a lock-step farm co-simulation over DDS "
      "(switching thrust tracking + APC-pitch down-regulation, I&I wind estimator). "
      "Reads its TurbineMeasurement and FarmReference, publishes TurbineCommand and "
      "TurbineStatus.");
  if (const auto rc = runtime.parse(argc, argv)) return *rc;
  std::optional<sim::FarmScenario> scenario;
  return runtime.run([&] {
    scenario.emplace(sim::load_farm_scenario(runtime.scenario_file()));
    const std::uint16_t id = runtime.turbine_id();
    bool found = false;
    for (auto t : sim::turbine_ids(*scenario)) found = found || t == id;
    if (!found)
      throw core::ConfigError("command line", "--turbine-id",
                              "a turbine of the farm (1.." +
                                  std::to_string(scenario->farm.turbines.size()) + "), got " +
                                  std::to_string(id));
    // An agent reads its own turbine's measurements, trims and references only.
    return transport::service::ServicePlan{
        sim::scenario_hash(*scenario), {id}, [&](transport::lockstep::Participant& p) {
          sim::run_agent_service(p, *scenario, runtime.settings());
        }};
  });
}
