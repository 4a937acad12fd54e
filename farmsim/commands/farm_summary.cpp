#include "farmsim/commands/farm_summary.h"

#include <cstdio>

namespace farm::cli {

void print_farm_summary(const sim::FarmScenario& scenario, const nlohmann::json& summary,
                        double wall_s) {
  std::printf("%s: %zu turbines, %.0f s simulated in %.2f s (%.0fx real time)\n",
              scenario.name.c_str(), scenario.farm.turbines.size(), scenario.duration_s, wall_s,
              scenario.duration_s / wall_s);
  std::printf("  farm: mean power %.3f MW, energy %.4f MWh\n",
              summary["farm"]["mean_power_MW"].get<double>(),
              summary["farm"]["energy_MWh"].get<double>());
  std::printf("  %4s %10s %10s %12s %12s\n", "id", "wind m/s", "power MW", "max thrust kN",
              "mode switch");
  for (const auto& t : summary["turbines"]) {
    std::printf("  %4d %10.3f %10.3f %12.1f %12ld\n", t["id"].get<int>(),
                t["mean_wind_m_s"].get<double>(), t["mean_power_MW"].get<double>(),
                t["max_thrust_kN"].get<double>(),
                t["mode_switches"].is_null() ? -1L : t["mode_switches"].get<long>());
  }
  if (const auto& r = summary["rejected_samples"]; r["total"].get<long>() > 0) {
    std::printf(
        "  rejected samples: %ld (non-finite %ld, out of range %ld, unknown turbine %ld, "
        "past step %ld, duplicate %ld, foreign writer %ld)\n",
        r["total"].get<long>(), r["non_finite"].get<long>(), r["out_of_range"].get<long>(),
        r["unknown_turbine"].get<long>(), r["past_step"].get<long>(), r["duplicate"].get<long>(),
        r["foreign_writer"].get<long>());
  }
}

}  // namespace farm::cli
