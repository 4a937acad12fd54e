// libFuzzer target: the FLORIS v4 input YAML, read by the farm loader (its corpus is FLORIS files).
// Bytes -> configs/farms/fuzz_floris.yaml (fuzz_support.h) -> core::load_farm_config; only
// core::ConfigError may come out.
#include <spdlog/spdlog.h>

#include <cstddef>
#include <cstdint>

#include "core/farm/farm_config.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return farm::fuzz::fuzz_loader(data, size, "farms", "fuzz_floris.yaml", [](const auto& file) {
    (void)farm::core::load_farm_config(file);
  });
}
