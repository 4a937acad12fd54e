// libFuzzer target: the performance-table CSV reader.
// Bytes -> configs/turbines/fuzz_input.csv (fuzz_support.h) -> core::read_performance_csv; only
// core::ConfigError may come out.
#include <spdlog/spdlog.h>

#include <cstddef>
#include <cstdint>

#include "core/performance/performance_table.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return farm::fuzz::fuzz_loader(data, size, "turbines", "fuzz_input.csv", [](const auto& file) {
    (void)farm::core::read_performance_csv(file);
  });
}
