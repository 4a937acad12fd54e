#include "scenario/run_header.h"

#include <cmath>

#include "core/config/input_file.h"

namespace farm::sim {

RunHeader read_run_header(const core::YamlMap& top, const std::filesystem::path& file) {
  RunHeader h;
  h.text = core::read_input_file(file, "a scenario YAML file");
  h.name = top.string("name");
  top.string_or("description", "");
  h.duration_s = top.number("duration_s", {0.0, 1e7, true, false});
  h.control_step_s = top.number("control_step_s", {1e-4, 1.0});
  const double steps = h.duration_s / h.control_step_s;
  h.steps = std::lround(steps);
  if (std::abs(steps - static_cast<double>(h.steps)) > 1e-9 * steps) {
    top.fail("duration_s", "expected a whole number of control steps (control_step_s = " +
                               std::to_string(h.control_step_s) + " s)");
  }
  h.output_every = top.integer_or("output_every", 1, 1, 1000000);
  h.seed = top.unsigned_integer("seed");
  return h;
}

}  // namespace farm::sim
