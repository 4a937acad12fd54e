#include "farmsim/lib/scenario.h"

#include "core/config/yaml_reader.h"
#include "plant/inflow/wind_factory.h"
#include "scenario/run_header.h"

namespace farm::sim {

Scenario load_scenario(const std::filesystem::path& file) {
  core::YamlMap top(core::load_yaml_file(file), file);
  Scenario s;
  s.file = file;
  const RunHeader h = read_run_header(top, file);
  s.name = h.name;
  s.text = h.text;
  s.duration_s = h.duration_s;
  s.control_step_s = h.control_step_s;
  s.steps = h.steps;
  s.output_every = h.output_every;
  s.seed = h.seed;
  s.turbine = core::load_turbine_config(top.path("turbine"));
  s.controller = control::load_controller_config(top.path("controller"), s.turbine);
  s.wind = plant::parse_wind(top, "wind",
                             {s.turbine.rotor.radius_m, s.duration_s, s.control_step_s, s.seed});
  s.power_reference_w = core::make_constant(s.turbine.generator.rated_power_w);
  if (const auto refs = top.optional_map("references")) {
    if (refs->has("power_w")) s.power_reference_w = core::parse_signal(*refs, "power_w");
    if (refs->has("thrust_limit_n")) s.thrust_limit_n = core::parse_signal(*refs, "thrust_limit_n");
    refs->finish();
  }
  top.finish();
  return s;
}

}  // namespace farm::sim
