// libFuzzer target: the scenario YAML loaders, chosen as farmsim chooses them: a file with a
// `farm:` key is a farm scenario (sim::load_farm_scenario: farm, controllers, wind, references,
// farm controller, real-time faults), any other a single-turbine one (sim::load_scenario).
// Bytes -> configs/scenarios/fuzz_input.yaml (fuzz_support.h); only core::ConfigError may come out.
#include <spdlog/spdlog.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "farmsim/lib/scenario.h"
#include "fuzz/fuzz_support.h"
#include "scenario/farm_scenario.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return farm::fuzz::fuzz_loader(data, size, "scenarios", "fuzz_input.yaml",
                                 [](const std::filesystem::path& file) {
                                   if (farm::sim::is_farm_scenario(file))
                                     (void)farm::sim::load_farm_scenario(file);
                                   else
                                     (void)farm::sim::load_scenario(file);
                                 });
}
