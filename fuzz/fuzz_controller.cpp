// libFuzzer target: the turbine controller YAML loader.
// Bytes -> configs/controllers/fuzz_input.yaml (fuzz_support.h) -> control::load_controller_config
// against each shipped turbine it is checked with (NREL 5 MW, DTU 10 MW); only core::ConfigError
// may come out.
#include <spdlog/spdlog.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "core/turbine/turbine_config.h"
#include "fuzz/fuzz_support.h"
#include "turbine_agent/control/controller_config.h"

namespace {
const farm::core::TurbineConfig& turbine(const char* file) {
  return *new farm::core::TurbineConfig(farm::core::load_turbine_config(
      std::filesystem::path(FARM_SOURCE_DIR) / "configs/turbines" / file));
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const farm::core::TurbineConfig& nrel5mw = turbine("nrel5mw.yaml");
  static const farm::core::TurbineConfig& dtu10mw = turbine("dtu10mw.yaml");
  return farm::fuzz::fuzz_loader(data, size, "controllers", "fuzz_input.yaml",
                                 [](const std::filesystem::path& file) {
                                   for (const auto* t : {&nrel5mw, &dtu10mw}) {
                                     try {
                                       (void)farm::control::load_controller_config(file, *t);
                                     } catch (const farm::core::ConfigError& e) {
                                       if (e.file().empty()) throw;
                                     }
                                   }
                                 });
}
