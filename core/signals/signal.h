#pragma once
// Time signals: scalar functions of simulation time for references (power demand, thrust
// limits) and inflow (wind speed).
//
// A Signal is immutable and pure: `at(t_s)` depends on nothing but t_s, so the same signal can be
// shared by threads and processes and always gives the same value for the same time.
//
// Kinds and their equations (knots t_0 < t_1 < ... < t_{n-1}, values v_i):
//   constant     s(t) = c
//   steps        s(t) = initial for t < t_0;  v_i for t_i <= t < t_{i+1};  v_{n-1} for t >= t_{n-1}
//   ramps        s(t) = v_0 for t <= t_0;  v_{n-1} for t >= t_{n-1};  between knots
//                s(t) = v_i + (v_{i+1} - v_i) (t - t_i) / (t_{i+1} - t_i)
//   time series  linear: as ramps;  previous (zero-order hold): v_i for t_i <= t < t_{i+1},
//                v_0 before t_0, v_{n-1} after t_{n-1}
//   scaled       s(t) = base + amplitude * r(t + time_shift_s)
// At a knot every kind returns the knot's value exactly (bit for bit), so tabulated data such as
// the AGC test signal read back unchanged at its own sample times.
//
// YAML forms accepted by parse_signal (the value under `key`):
//   wind: 11.4                                    a bare number: constant
//   wind: {type: constant, value: 11.4}
//   wind: {type: steps, initial: 8, times_s: [100, 200], values: [10, 12]}
//   wind: {type: ramps, times_s: [0, 100, 200], values: [8, 12, 12]}
//   wind: {type: csv, file: winds/met.csv, column: u_m_s,
//          time_column: time_s,          # default time_s
//          interpolation: linear,        # linear (default) or previous (zero-order hold)
//          scale: 1, offset: 0}          # s(t) = offset + scale * series(t); defaults 1 and 0
//   p_ref: {type: agc, base: 3.5e6, amplitude: 0.5e6,
//           time_shift_s: 114,           # default 0: s(t) = base + amplitude * r(t + shift)
//           file: signals/my_agc.csv}    # default: default_agc_signal_path()
// A relative `file` is resolved against the folder of the YAML file. An AGC file is a CSV with
// columns `time_s` and `r` (what write_csv_series writes), linearly interpolated as the seed
// authors' code does (interp1). Times must be finite and strictly increasing, `times_s` and
// `values` of equal length, every number finite. Every error is a ConfigError naming the file
// and the key path (`wind.times_s[2]`), or for CSV content the CSV file, line and column.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/config/yaml_reader.h"

namespace farm::core {

class Signal {
 public:
  virtual ~Signal() = default;
  virtual double at(double t_s) const = 0;
};

using SignalPtr = std::shared_ptr<const Signal>;

enum class Interpolation {
  kLinear,    // straight line between samples
  kPrevious,  // zero-order hold: the last sample at or before t
};

// The make_* functions throw std::invalid_argument on programming errors (empty or unequal
// vectors, non-finite numbers, times not strictly increasing); parse_signal checks the same
// conditions first and reports them as ConfigErrors with the key path.
SignalPtr make_constant(double value);
// The value jumps to values[i] at times_s[i] and is held until the next time.
SignalPtr make_steps(double initial, std::vector<double> times_s, std::vector<double> values);
// Piecewise linear through the points, held constant before the first and after the last.
SignalPtr make_ramps(std::vector<double> times_s, std::vector<double> values);
// Samples interpolated as `interp` says, held constant outside [times_s.front(), times_s.back()].
SignalPtr make_time_series(std::vector<double> times_s, std::vector<double> values,
                           Interpolation interp);
// base + amplitude * r(t + time_shift_s).
SignalPtr make_scaled(SignalPtr r, double base, double amplitude, double time_shift_s);

struct CsvSeries {
  std::vector<double> times_s, values;
};

// Reads two columns of a comma-separated file. Lines whose first non-blank character is '#' and
// blank lines are skipped; the first other line is the header of column names. Every data row
// has as many fields as the header. ConfigError (file, line, column name) on a missing file or
// column, a non-numeric or non-finite field, no data rows, or a time not greater than the one
// before.
CsvSeries read_csv_series(const std::filesystem::path& file, const std::string& time_column,
                          const std::string& value_column);

// Writes `# <comment>` lines, a header `time_column,value_column` and one row per sample with
// %.17g formatting (locale independent), so read_csv_series gives back the same doubles bit for
// bit. Comments must not contain line breaks. Throws std::invalid_argument on an invalid series
// and std::runtime_error if the file cannot be written.
void write_csv_series(const std::filesystem::path& out,
                      const std::vector<std::string>& header_comments,
                      const std::string& time_column, const std::string& value_column,
                      const CsvSeries& series);

// Shipped data's root (holds `configs/`): at first use $FARM_DATA_ROOT if set and not empty (a
// relocated install), else the compile-time FARM_DATA_ROOT if defined, else empty (unknown).
void set_data_root(std::filesystem::path root);
std::filesystem::path data_root();
// <data root>/configs/signals/agc_test_signal_40min.csv, or an empty path when the data root is
// unknown (then a scenario has to name the AGC `file:` itself).
std::filesystem::path default_agc_signal_path();

// Parses the signal under `key` of `parent` (marking it read). `key` is used in error messages
// with the parent's key path, e.g. `turbines[0].wind.values`.
SignalPtr parse_signal(const YamlMap& parent, const std::string& key);

}  // namespace farm::core
