#include "scenario/farm_references.h"

#include <xxhash.h>

#include <cmath>
#include <optional>

#include "farm_controller/dispatch/health_schedule.h"

namespace farm::sim {

std::vector<StartReference> start_references(const FarmScenario& s) {
  std::vector<StartReference> out;
  std::optional<farmctl::HealthSchedule> health;
  if (s.farm_controller) health.emplace(s.farm_controller->health);
  for (std::size_t i = 0; i < s.farm.turbines.size(); ++i) {
    if (health) {
      out.push_back({s.farm.turbines[i].type->dynamics->generator.rated_power_w,
                     health->thrust_limit_n(i, 0.0)});
    } else {
      out.push_back({s.references[i].power_w->at(0.0), thrust_limit_at(s.references[i], 0, 0.0)});
    }
  }
  return out;
}

std::uint64_t scenario_hash(const FarmScenario& s) {
  return XXH3_64bits(s.text.data(), s.text.size());
}

std::vector<std::uint16_t> turbine_ids(const FarmScenario& s) {
  std::vector<std::uint16_t> ids;
  for (const auto& t : s.farm.turbines) ids.push_back(static_cast<std::uint16_t>(t.id));
  return ids;
}

std::int64_t control_step_ns(const FarmScenario& s) {
  return static_cast<std::int64_t>(std::llround(s.control_step_s * 1e9));
}

}  // namespace farm::sim
