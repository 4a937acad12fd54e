#include "plant/inflow/wind_factory.h"

#include "plant/inflow/kaimal_turbulence.h"

namespace farm::plant {

core::SignalPtr parse_wind(const core::YamlMap& parent, const std::string& key,
                           const WindContext& context) {
  const YAML::Node node = parent.node(key);
  if (node.IsMap() && node["type"] && node["type"].Scalar() == "turbulent") {
    const core::YamlMap m = parent.map(key);
    m.string("type");
    KaimalParameters p;
    p.mean_wind_m_s = m.number("mean_m_s", {3.0, 30.0});
    p.turbulence_intensity = m.number("turbulence_intensity", {0.0, 0.5});
    p.length_scale_m = m.number_or("length_scale_m", p.length_scale_m, core::Range::positive());
    m.finish();
    p.rotor_radius_m = context.rotor_radius_m;
    p.duration_s = context.duration_s;
    // Sampled at the control step; the plant interpolates linearly between samples.
    p.dt_s = context.dt_s;
    p.seed = context.seed;
    return make_turbulent_wind(p);
  }
  return core::parse_signal(parent, key);
}

}  // namespace farm::plant
