#pragma once
// FarmConfig: a wind-farm layout with turbine types, ambient conditions and wake settings.
// Read from the project's farm YAML (configs/farms/NAME.yaml) or from a FLORIS input YAML
// (detected by its `farm:` and `flow_field:` blocks).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/farm/wake_settings.h"
#include "core/turbine/turbine_config.h"

namespace farm::core {

// Steady power and thrust curve of a turbine type (FLORIS `power_thrust_table`), when given.
struct PowerThrustTable {
  std::vector<double> wind_speed_m_s, power_w, thrust_coefficient;
};

struct FarmTurbineType {
  std::string name;
  std::filesystem::path file;
  double rotor_diameter_m = 0;
  double hub_height_m = 0;
  double ref_tilt_deg = 0;  // rotor tilt (FLORIS ref_tilt); 0 for our turbine configs
  std::shared_ptr<const TurbineConfig>
      dynamics;  // our turbine model; nullptr for a FLORIS-only type
  std::shared_ptr<const PowerThrustTable> table;  // nullptr when the type has no table
};

struct FarmTurbine {
  int id = 0;  // 1-based, in file order
  double x_m = 0;
  double y_m = 0;
  std::shared_ptr<const FarmTurbineType> type;
};

struct FarmConfig {
  std::string name;
  std::filesystem::path file;
  std::vector<FarmTurbine> turbines;
  AmbientConditions ambient;
  WakeSettings wake;
};

FarmConfig load_farm_config(const std::filesystem::path& file);

}  // namespace farm::core
