#pragma once
// The keys every scenario starts with, single-turbine or farm: name, description, duration,
// control step (a whole number of steps), output decimation and the explicit seed; plus the
// file's bytes for the manifest.
#include <cstdint>
#include <filesystem>
#include <string>

#include "core/config/yaml_reader.h"

namespace farm::sim {

struct RunHeader {
  std::string name;
  std::string text;
  double duration_s = 0;
  double control_step_s = 0;
  long steps = 0;
  int output_every = 1;
  std::uint64_t seed = 0;
};

RunHeader read_run_header(const core::YamlMap& top, const std::filesystem::path& file);

// Copies the header's fields into a scenario (single-turbine or farm): both keep them under the
// same names.
template <class ScenarioT>
void apply_run_header(const RunHeader& h, ScenarioT& s) {
  s.name = h.name;
  s.text = h.text;
  s.duration_s = h.duration_s;
  s.control_step_s = h.control_step_s;
  s.steps = h.steps;
  s.output_every = h.output_every;
  s.seed = h.seed;
}

}  // namespace farm::sim
