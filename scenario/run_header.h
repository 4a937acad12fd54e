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

}  // namespace farm::sim
