// libFuzzer target: the turbine YAML loader.
// Bytes -> configs/turbines/fuzz_input.yaml (fuzz_support.h) -> core::load_turbine_config; only
// core::ConfigError may come out.
#include <spdlog/spdlog.h>

#include <cstddef>
#include <cstdint>

#include "core/turbine/turbine_config.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return farm::fuzz::fuzz_loader(data, size, "turbines", "fuzz_input.yaml", [](const auto& file) {
    (void)farm::core::load_turbine_config(file);
  });
}
