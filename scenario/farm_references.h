#pragma once
// The scenario's facts that several roles of a farm run evaluate: the ambient conditions at t, a
// turbine's thrust limit at control step k, the reference period and the references in force at
// step 0. Every role derives them from the scenario alone, so no role builds another's node to
// learn them.
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "scenario/farm_scenario.h"

namespace farm::sim {

// The limit at control step k (t = k dt); none (+infinity) before its first step.
inline double thrust_limit_at(const TurbineReferenceSignals& r, long k, double t_s) {
  if (!r.thrust_limit_n || k < r.thrust_limit_from_step)
    return std::numeric_limits<double>::infinity();
  return r.thrust_limit_n->at(t_s);
}

// The farm's ambient conditions at t, direction wrapped to [0, 360).
inline core::AmbientConditions ambient_at(const FarmScenario& s, double t_s) {
  core::AmbientConditions a = s.farm.ambient;
  a.wind_speed_m_s = s.wind_speed_m_s->at(t_s);
  a.direction_deg = std::fmod(std::fmod(s.wind_direction_deg->at(t_s), 360.0) + 360.0, 360.0);
  a.turbulence_intensity = s.turbulence_intensity;
  return a;
}

// M, the control steps between two farm-controller steps (Start.reference_period_steps): the
// dispatch period of a `farm_controller:` block, else 1 (the scenario's references, relayed).
inline long reference_period_steps(const FarmScenario& s) {
  return s.farm_controller ? s.farm_controller->period_steps : 1;
}

// True when a reference may take effect at step j (Start.reference_period_steps M); a lock-step
// agent then takes one unless the one in force still holds.
inline bool reference_due(long j, long period_steps) {
  return j == 0 || (j - 1) % period_steps == 0;
}

// The references in force at step 0, one per turbine in farm order: what the plant trims each
// turbine to and what the farm controller sends first.
struct StartReference {
  double power_w = 0;
  double thrust_limit_n = 0;  // +infinity: none
};
// Dispatching: greedy (rated power) under the thrust limit the health schedule has in force at
// t = 0 (a turbine damaged from the start begins at its limit); otherwise the scenario's
// references at t = 0.
std::vector<StartReference> start_references(const FarmScenario& s);

// The scenario hash every participant announces (XXH3 of the scenario text).
std::uint64_t scenario_hash(const FarmScenario& s);
// Turbine ids in farm order.
std::vector<std::uint16_t> turbine_ids(const FarmScenario& s);
// The control step in nanoseconds, as the Start carries it.
std::int64_t control_step_ns(const FarmScenario& s);

}  // namespace farm::sim
