#include "scenario/controller_model.h"

#include <algorithm>
#include <string>

namespace farm::sim {

core::TurbineConfig ControllerModel::controller_turbine(const core::TurbineConfig& plant) const {
  core::TurbineConfig t = turbine_file ? core::load_turbine_config(*turbine_file) : plant;
  if (air_density_kg_m3) t.air_density_kg_m3 = *air_density_kg_m3;
  return t;
}

bool ControllerModel::applies_to(int turbine_id) const {
  return turbine_ids.empty() ||
         std::find(turbine_ids.begin(), turbine_ids.end(), turbine_id) != turbine_ids.end();
}

ControllerModel read_controller_model(const core::YamlMap& block, bool farm) {
  ControllerModel m;
  if (block.has("turbine")) m.turbine_file = block.path("turbine", "a turbine file");
  if (block.has("air_density_kg_m3"))
    m.air_density_kg_m3 = block.number("air_density_kg_m3", {0.5, 2.0});
  m.thrust_bias = block.number_or("thrust_bias", 1.0, {0.5, 1.5});
  if (farm && block.has("turbines")) {
    for (const double id : block.numbers("turbines", {1.0, 65535.0})) {
      if (id != static_cast<double>(static_cast<int>(id)))
        block.fail("turbines", "expected whole turbine ids, got " + std::to_string(id));
      m.turbine_ids.push_back(static_cast<int>(id));
    }
  }
  block.finish();
  return m;
}

}  // namespace farm::sim
