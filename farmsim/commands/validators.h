#pragma once
// Command-line checks for physical values. CLI11's Range lets NaN through (every comparison
// with NaN is false) and says nothing of units; these name the unit and refuse non-finite text.
#include <CLI/CLI.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace farm::cli {

// A finite number in [min, max] (in (min, max] when min_exclusive), in `unit`.
inline CLI::Validator finite_in(double min, double max, const std::string& unit,
                                bool min_exclusive = false) {
  const std::string range = std::string(min_exclusive ? "(" : "[") + CLI::detail::to_string(min) +
                            ", " + CLI::detail::to_string(max) + "]" +
                            (unit.empty() ? "" : " " + unit);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = std::numeric_limits<double>::quiet_NaN();
        std::size_t used = 0;
        try {
          v = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        const bool inside = used == text.size() && std::isfinite(v) &&
                            (min_exclusive ? v > min : v >= min) && v <= max;
        return inside ? std::string() : "expected a finite number in " + range;
      },
      "in " + range);
}

}  // namespace farm::cli
