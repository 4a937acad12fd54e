#include "farmsim/lib/scenario.h"

#include <algorithm>

#include "core/config/yaml_reader.h"
#include "plant/inflow/wind_factory.h"
#include "scenario/controller_model.h"
#include "scenario/run_header.h"

namespace farm::sim {

Scenario load_scenario(const std::filesystem::path& file) {
  core::YamlMap top(core::load_yaml_file(file), file);
  Scenario s;
  s.file = file;
  apply_run_header(read_run_header(top, file), s);
  s.turbine = core::load_turbine_config(top.path("turbine", "a turbine file"));
  ControllerModel model;
  if (const auto block = top.optional_map("controller_model"))
    model = read_controller_model(*block, false);
  s.controller_turbine = model.controller_turbine(s.turbine);
  s.controller = control::load_controller_config(top.path("controller", "a controller file"),
                                                 s.controller_turbine);
  s.controller.thrust.calibration *= model.thrust_bias;
  // The scenario may ask the thrust loop for its own margin below the limit (the paper's case
  // tracks the limit itself: 0).
  s.controller.thrust.thrust_margin =
      top.number_or("thrust_margin", s.controller.thrust.thrust_margin, {0.0, 0.5, false, true});
  s.wind = plant::parse_wind(top, "wind",
                             {s.turbine.rotor.radius_m, s.duration_s, s.control_step_s, s.seed});
  // Physical range at load, not as a trim failure later: sampled at every control step (at most
  // a million samples over the run).
  const long samples = std::min<long>(s.steps, 1000000);
  for (long k = 0; k <= samples; ++k) {
    const double t = s.duration_s * static_cast<double>(k) / static_cast<double>(samples);
    const double v = s.wind->at(t);
    if (!(v >= 0.0 && v <= 50.0))
      top.fail("wind", "expected a wind speed in [0, 50] m/s at every time, got " +
                           std::to_string(v) + " at t = " + std::to_string(t) + " s");
  }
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
