#pragma once
// Wind inflow from a scenario: any core signal (constant, steps, ramps, csv) or
// `{type: turbulent, mean_m_s, turbulence_intensity, length_scale_m}`: rotor-effective Kaimal
// turbulence around the mean, seeded by the scenario's explicit seed.
#include <cstdint>
#include <string>

#include "core/config/yaml_reader.h"
#include "core/signals/signal.h"

namespace farm::plant {

struct WindContext {
  double rotor_radius_m = 0;
  double duration_s = 0;
  double dt_s = 0;
  std::uint64_t seed = 0;
};

core::SignalPtr parse_wind(const core::YamlMap& parent, const std::string& key,
                           const WindContext& context);

}  // namespace farm::plant
