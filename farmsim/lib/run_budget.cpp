#include "farmsim/lib/run_budget.h"

#include <cstdio>

#include "core/config/config_error.h"
#include "recorder/results/turbine_channels.h"

namespace farm::sim {
namespace {

// The farm-level channels of farm.csv (recorder/node/recorder.cpp).
constexpr double kFarmChannels = 7;

RunEstimate estimate(double steps, int output_every, double channels) {
  RunEstimate e;
  e.steps = steps;
  e.rows = steps / output_every + 1;
  e.channels = channels;
  e.output_bytes = e.rows * channels * 16;
  return e;
}

std::string bytes_text(double b) {
  char text[32];
  if (b >= (1u << 30))
    std::snprintf(text, sizeof text, "%.3g GiB", b / (1u << 30));
  else
    std::snprintf(text, sizeof text, "%.3g MiB", b / (1u << 20));
  return text;
}

}  // namespace

RunEstimate estimate_run(const Scenario& s) {
  return estimate(static_cast<double>(s.steps), s.output_every,
                  static_cast<double>(turbine_channel_names(true).size()));
}

RunEstimate estimate_run(const FarmScenario& s) {
  const double per_turbine = static_cast<double>(turbine_channel_names(true).size());
  return estimate(static_cast<double>(s.steps), s.output_every,
                  kFarmChannels + per_turbine * static_cast<double>(s.farm.turbines.size()));
}

void enforce_run_budget(const RunEstimate& e, const std::string& scenario_file, bool force) {
  if (force) return;
  if (e.steps <= kMaxRunSteps && e.output_bytes <= kMaxOutputBytes) return;
  char text[512];
  std::snprintf(text, sizeof text,
                "the run is %.3g steps and %.3g output rows x %.0f channels: about %s of CSV, "
                "past the budget of %.3g steps and %s on disk; shorten duration_s, raise "
                "output_every, or pass --force",
                e.steps, e.rows, e.channels, bytes_text(e.output_bytes).c_str(), kMaxRunSteps,
                bytes_text(kMaxOutputBytes).c_str());
  throw core::ConfigError(scenario_file, "duration_s", text);
}

}  // namespace farm::sim
