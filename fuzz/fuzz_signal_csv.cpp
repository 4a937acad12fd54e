// libFuzzer target: the signal CSV reader (two named columns).
// Bytes -> configs/signals/fuzz_input.csv (fuzz_support.h) -> core::read_csv_series(file, "time_s",
// "r"); only core::ConfigError may come out.
#include <spdlog/spdlog.h>

#include <cstddef>
#include <cstdint>

#include "core/signals/signal.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return farm::fuzz::fuzz_loader(data, size, "signals", "fuzz_input.csv", [](const auto& file) {
    (void)farm::core::read_csv_series(file, "time_s", "r");
  });
}
