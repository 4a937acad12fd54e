#include "transport/service/loop_support.h"

#include <string>

namespace farm::transport::service {

std::string id_list(const std::vector<std::uint16_t>& ids) {
  std::string out;
  for (std::size_t i = 0; i < ids.size() && i < 8; ++i)
    out += (i ? ", " : "") + std::to_string(ids[i]);
  if (ids.size() > 8) out += " and " + std::to_string(ids.size() - 8) + " more";
  return out;
}

std::string seconds(std::chrono::nanoseconds d) {
  return std::to_string(std::chrono::duration<double>(d).count()) + " s";
}

void check_start(Participant& p, const transport::Start& start, const ExpectedRun& expected) {
  const bool real_time = expected.real_time;
  std::string bad;
  if (start.step != 0) bad = "starts at step " + std::to_string(start.step) + ", not 0";
  if (start.n_steps != expected.steps)
    bad = "has " + std::to_string(start.n_steps) + " steps, the scenario " +
          std::to_string(expected.steps);
  if (start.n_turbines != expected.turbines)
    bad = "has " + std::to_string(start.n_turbines) + " turbines, the scenario " +
          std::to_string(expected.turbines);
  if (start.dt_ns != expected.dt_ns) bad = "has dt " + std::to_string(start.dt_ns) + " ns";
  if (start.reference_period_steps != expected.reference_period_steps)
    bad = "has reference period " + std::to_string(start.reference_period_steps) + " steps";
  if (start.real_time != real_time)
    bad = std::string("is ") + (start.real_time ? "real-time" : "lock-step") + ", this process " +
          (real_time ? "real-time" : "lock-step") + " (--real-time on every process or none)";
  if (!bad.empty()) {
    const std::string why = p.identity().name + ": the conductor's Start " + bad;
    p.fail(transport::StopReason::kFailed, why, 0);
    throw RunAborted(transport::StopReason::kFailed, why, 0);
  }
}

}  // namespace farm::transport::service
