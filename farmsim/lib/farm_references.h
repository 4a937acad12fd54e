#pragma once
// The scenario's time functions that several blocks of a farm run evaluate: the ambient
// conditions at t and a turbine's thrust limit at control step k.
#include <cmath>
#include <limits>

#include "farmsim/lib/farm_scenario.h"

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

}  // namespace farm::sim
