#include "plant/inflow/turbulence_sampling.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace farm::plant {

std::size_t turbulence_sample_count(double duration_s, double dt_s, const char* parameters) {
  const double ratio = duration_s / dt_s;
  if (!(ratio < static_cast<double>(kMaxTurbulenceSamples))) {
    throw std::invalid_argument(std::string(parameters) + ".duration_s: expected at most " +
                                std::to_string(kMaxTurbulenceSamples - 1) +
                                " time steps of dt_s, got " + std::to_string(ratio));
  }
  const double nearest = std::round(ratio);
  const double k =
      std::abs(ratio - nearest) <= 1e-9 * std::max(1.0, nearest) ? nearest : std::ceil(ratio);
  return static_cast<std::size_t>(std::max(k, 1.0)) + 1;
}

PhasePoint draw_phase(std::mt19937_64& rng) {
  double cx = 0.0, sy = 0.0, r2 = 0.0;
  do {
    cx = 2.0 * uniform01(rng) - 1.0;
    sy = 2.0 * uniform01(rng) - 1.0;
    r2 = cx * cx + sy * sy;
  } while (r2 > 1.0 || r2 < 0x1.0p-40);
  return {cx, sy, std::sqrt(r2)};
}

}  // namespace farm::plant
