#include "farmsim/lib/scenario.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/config/yaml_reader.h"
#include "plant/inflow/wind_factory.h"

namespace farm::sim {

Scenario load_scenario(const std::filesystem::path& file) {
  core::YamlMap top(core::load_yaml_file(file), file);
  Scenario s;
  s.file = file;
  {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream buf;
    buf << in.rdbuf();
    s.text = buf.str();
  }
  s.name = top.string("name");
  top.string_or("description", "");
  s.duration_s = top.number("duration_s", {0.0, 1e7, true, false});
  s.control_step_s = top.number("control_step_s", {1e-4, 1.0});
  const double steps = s.duration_s / s.control_step_s;
  s.steps = std::lround(steps);
  if (std::abs(steps - static_cast<double>(s.steps)) > 1e-9 * steps) {
    top.fail("duration_s", "expected a whole number of control steps (control_step_s = " +
                               std::to_string(s.control_step_s) + " s)");
  }
  s.output_every = top.integer_or("output_every", 1, 1, 1000000);
  s.seed = top.unsigned_integer("seed");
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
