#include "core/signals/signal.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "core/config/input_file.h"

namespace farm::core {

namespace {

constexpr const char* kDataRootEnvironmentVariable = "FARM_DATA_ROOT";

// Shortest text that reads back as the same double; locale independent, unlike printf.
std::string num(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

void check_series(const std::vector<double>& times_s, const std::vector<double>& values,
                  const char* who, bool allow_empty) {
  const std::string w = who;
  if (times_s.size() != values.size()) {
    throw std::invalid_argument(w + ": " + std::to_string(times_s.size()) + " times but " +
                                std::to_string(values.size()) + " values");
  }
  if (times_s.empty() && !allow_empty) throw std::invalid_argument(w + ": no samples");
  for (std::size_t i = 0; i < times_s.size(); ++i) {
    if (!std::isfinite(times_s[i]) || !std::isfinite(values[i])) {
      throw std::invalid_argument(w + ": sample " + std::to_string(i) + " is not finite");
    }
    if (i > 0 && !(times_s[i] > times_s[i - 1])) {
      throw std::invalid_argument(w + ": times must increase strictly, sample " +
                                  std::to_string(i) + " at " + num(times_s[i]) + " s");
    }
  }
}

class ConstantSignal final : public Signal {
 public:
  explicit ConstantSignal(double value) : value_(value) {}
  double at(double) const override { return value_; }

 private:
  double value_;
};

class StepsSignal final : public Signal {
 public:
  StepsSignal(double initial, std::vector<double> times_s, std::vector<double> values)
      : initial_(initial), times_s_(std::move(times_s)), values_(std::move(values)) {}

  double at(double t_s) const override {
    // upper_bound: the first knot strictly after t, so a knot's own time already has its value.
    const auto it = std::upper_bound(times_s_.begin(), times_s_.end(), t_s);
    if (it == times_s_.begin()) return initial_;
    return values_[static_cast<std::size_t>(it - times_s_.begin()) - 1];
  }

 private:
  double initial_;
  std::vector<double> times_s_, values_;
};

class TableSignal final : public Signal {
 public:
  TableSignal(std::vector<double> times_s, std::vector<double> values, Interpolation interp)
      : times_s_(std::move(times_s)), values_(std::move(values)), interp_(interp) {}

  double at(double t_s) const override {
    if (t_s <= times_s_.front()) return values_.front();
    if (t_s >= times_s_.back()) return values_.back();
    const auto it = std::upper_bound(times_s_.begin(), times_s_.end(), t_s);
    const std::size_t i = static_cast<std::size_t>(it - times_s_.begin()) - 1;
    if (interp_ == Interpolation::kPrevious) return values_[i];
    // Written so that t == t_i gives v_i exactly (the fraction is exactly 0).
    const double frac = (t_s - times_s_[i]) / (times_s_[i + 1] - times_s_[i]);
    return values_[i] + (values_[i + 1] - values_[i]) * frac;
  }

 private:
  std::vector<double> times_s_, values_;
  Interpolation interp_;
};

class ScaledSignal final : public Signal {
 public:
  ScaledSignal(SignalPtr r, double base, double amplitude, double time_shift_s)
      : r_(std::move(r)), base_(base), amplitude_(amplitude), time_shift_s_(time_shift_s) {}

  double at(double t_s) const override { return base_ + amplitude_ * r_->at(t_s + time_shift_s_); }

 private:
  SignalPtr r_;
  double base_, amplitude_, time_shift_s_;
};

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

const std::vector<std::string> kSignalTypes = {"constant", "steps", "ramps", "csv", "agc"};

std::string signal_forms() {
  return "expected a number (a constant) or a mapping with `type:` one of {" + join(kSignalTypes) +
         "}";
}

// Strictly increasing times, reported at the first offending index.
void require_increasing(const YamlMap& m, const std::string& key, const std::vector<double>& t) {
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!(t[i] > t[i - 1])) {
      m.fail(key + "[" + std::to_string(i) + "]",
             "expected times strictly increasing, got " + num(t[i]) + " after " + num(t[i - 1]));
    }
  }
}

void require_same_length(const YamlMap& m, const std::vector<double>& times_s,
                         const std::vector<double>& values) {
  if (values.size() != times_s.size()) {
    m.fail("values", "expected " + std::to_string(times_s.size()) +
                         " values, one per entry of times_s, got " + std::to_string(values.size()));
  }
}

std::mutex& data_root_mutex() {
  static std::mutex m;
  return m;
}

std::filesystem::path initial_data_root() {
  if (const char* env = std::getenv(kDataRootEnvironmentVariable); env != nullptr && *env != '\0')
    return env;
#ifdef FARM_DATA_ROOT
  return FARM_DATA_ROOT;
#else
  return {};
#endif
}

// Where the data root in force came from, for error messages.
std::string data_root_source() {
  const char* env = std::getenv(kDataRootEnvironmentVariable);
  if (env != nullptr && *env != '\0' && data_root() == std::filesystem::path(env))
    return std::string("from the environment variable ") + kDataRootEnvironmentVariable;
  return std::string("the compiled-in one; the environment variable ") +
         kDataRootEnvironmentVariable + " overrides it";
}

std::filesystem::path& data_root_storage() {
  static std::filesystem::path root = initial_data_root();
  return root;
}

}  // namespace

SignalPtr make_constant(double value) {
  if (!std::isfinite(value)) throw std::invalid_argument("make_constant: value is not finite");
  return std::make_shared<ConstantSignal>(value);
}

SignalPtr make_steps(double initial, std::vector<double> times_s, std::vector<double> values) {
  if (!std::isfinite(initial)) throw std::invalid_argument("make_steps: initial is not finite");
  check_series(times_s, values, "make_steps", /*allow_empty=*/true);
  return std::make_shared<StepsSignal>(initial, std::move(times_s), std::move(values));
}

SignalPtr make_ramps(std::vector<double> times_s, std::vector<double> values) {
  check_series(times_s, values, "make_ramps", /*allow_empty=*/false);
  return std::make_shared<TableSignal>(std::move(times_s), std::move(values),
                                       Interpolation::kLinear);
}

SignalPtr make_time_series(std::vector<double> times_s, std::vector<double> values,
                           Interpolation interp) {
  check_series(times_s, values, "make_time_series", /*allow_empty=*/false);
  return std::make_shared<TableSignal>(std::move(times_s), std::move(values), interp);
}

SignalPtr make_scaled(SignalPtr r, double base, double amplitude, double time_shift_s) {
  if (!r) throw std::invalid_argument("make_scaled: no signal to scale");
  if (!std::isfinite(base) || !std::isfinite(amplitude) || !std::isfinite(time_shift_s)) {
    throw std::invalid_argument("make_scaled: base, amplitude and time shift must be finite");
  }
  return std::make_shared<ScaledSignal>(std::move(r), base, amplitude, time_shift_s);
}

CsvSeries read_csv_series(const std::filesystem::path& file, const std::string& time_column,
                          const std::string& value_column) {
  const std::string name = file.string();
  std::istringstream in(read_input_file(file, "a CSV file"));

  std::vector<std::string> header;
  std::size_t time_index = 0, value_index = 0;
  CsvSeries out;
  std::string raw;
  int line_no = 0;
  int header_line = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    const std::string where = "line " + std::to_string(line_no);
    std::vector<std::string> fields = split_fields(line);

    if (header.empty()) {
      header = std::move(fields);
      header_line = line_no;
      auto find = [&](const std::string& column) {
        const auto first = std::find(header.begin(), header.end(), column);
        if (first == header.end()) {
          throw ConfigError(name, where + " (header)",
                            "no column '" + column +
                                "'; the columns are: " + printable_excerpt(join(header), 200));
        }
        if (std::find(first + 1, header.end(), column) != header.end()) {
          throw ConfigError(name, where + " (header)", "column '" + column + "' appears twice");
        }
        return static_cast<std::size_t>(first - header.begin());
      };
      time_index = find(time_column);
      value_index = find(value_column);
      continue;
    }

    if (fields.size() != header.size()) {
      throw ConfigError(name, where,
                        "expected " + std::to_string(header.size()) +
                            " comma-separated fields as in the header, got " +
                            std::to_string(fields.size()));
    }
    auto parse = [&](std::size_t index) {
      const std::string& f = fields[index];
      double v = 0.0;
      const auto res = std::from_chars(f.data(), f.data() + f.size(), v);
      if (f.empty() || res.ec != std::errc() || res.ptr != f.data() + f.size() ||
          !std::isfinite(v)) {
        throw ConfigError(name, where + ", column '" + printable_excerpt(header[index]) + "'",
                          "expected a finite number, got '" + printable_excerpt(f) + "'");
      }
      return v;
    };
    const double t = parse(time_index);
    const double v = parse(value_index);
    if (!out.times_s.empty() && !(t > out.times_s.back())) {
      throw ConfigError(name, where + ", column '" + time_column + "'",
                        "expected a time greater than the previous row's " +
                            num(out.times_s.back()) + " (times must increase strictly), got " +
                            num(t));
    }
    out.times_s.push_back(t);
    out.values.push_back(v);
  }
  if (header.empty()) throw ConfigError(name, "header", "no header line with column names");
  if (out.times_s.empty()) {
    throw ConfigError(name, "line " + std::to_string(header_line) + " (header)",
                      "no data rows after the header");
  }
  return out;
}

void write_csv_series(const std::filesystem::path& out,
                      const std::vector<std::string>& header_comments,
                      const std::string& time_column, const std::string& value_column,
                      const CsvSeries& series) {
  check_series(series.times_s, series.values, "write_csv_series", /*allow_empty=*/false);
  for (const auto& c : header_comments) {
    if (c.find_first_of("\r\n") != std::string::npos) {
      throw std::invalid_argument("write_csv_series: a comment contains a line break");
    }
  }
  for (const auto* column : {&time_column, &value_column}) {
    if (column->empty() || trim(*column) != *column ||
        column->find_first_of(",#\r\n") != std::string::npos) {
      throw std::invalid_argument("write_csv_series: invalid column name '" + *column + "'");
    }
  }

  std::ofstream f(out, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error(out.string() + ": cannot open for writing");
  for (const auto& c : header_comments) f << "# " << c << '\n';
  f << time_column << ',' << value_column << '\n';
  char buf[64];
  for (std::size_t i = 0; i < series.times_s.size(); ++i) {
    // to_chars with general format and precision 17 is printf's %.17g in the "C" locale.
    auto res =
        std::to_chars(buf, buf + sizeof buf, series.times_s[i], std::chars_format::general, 17);
    *res.ptr++ = ',';
    res =
        std::to_chars(res.ptr, buf + sizeof buf, series.values[i], std::chars_format::general, 17);
    *res.ptr++ = '\n';
    f.write(buf, res.ptr - buf);
  }
  f.flush();
  if (!f) throw std::runtime_error(out.string() + ": write failed");
}

void set_data_root(std::filesystem::path root) {
  const std::lock_guard<std::mutex> lock(data_root_mutex());
  data_root_storage() = std::move(root);
}

std::filesystem::path data_root() {
  const std::lock_guard<std::mutex> lock(data_root_mutex());
  return data_root_storage();
}

std::filesystem::path default_agc_signal_path() {
  const std::filesystem::path root = data_root();
  if (root.empty()) return {};
  return (root / "configs" / "signals" / "agc_test_signal_40min.csv").lexically_normal();
}

SignalPtr parse_signal(const YamlMap& parent, const std::string& key) {
  const YAML::Node node = parent.node(key);
  if (node.IsScalar()) {
    double v = 0.0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      parent.fail(key, signal_forms() + ", got '" + node.Scalar() + "'");
    }
    if (!std::isfinite(v)) parent.fail(key, "expected a finite number, got " + node.Scalar());
    return make_constant(v);
  }
  if (!node.IsMap()) parent.fail(key, signal_forms());

  const YamlMap m = parent.map(key);
  const std::string type = m.choice("type", kSignalTypes);
  SignalPtr signal;
  if (type == "constant") {
    signal = make_constant(m.number("value"));
  } else if (type == "steps") {
    const double initial = m.number("initial");
    std::vector<double> times_s = m.numbers("times_s");
    require_increasing(m, "times_s", times_s);
    std::vector<double> values = m.numbers("values");
    require_same_length(m, times_s, values);
    signal = make_steps(initial, std::move(times_s), std::move(values));
  } else if (type == "ramps") {
    std::vector<double> times_s = m.numbers("times_s");
    require_increasing(m, "times_s", times_s);
    std::vector<double> values = m.numbers("values");
    require_same_length(m, times_s, values);
    signal = make_ramps(std::move(times_s), std::move(values));
  } else if (type == "csv") {
    const std::filesystem::path file = m.path("file", "a signal CSV file");
    if (!is_existing_file(file)) {
      m.fail("file", "file '" + printable_excerpt(file.string(), 200) + "' does not exist");
    }
    const std::string time_column = m.string_or("time_column", "time_s");
    const std::string column = m.string("column");
    const std::string interp = m.choice_or("interpolation", {"linear", "previous"}, "linear");
    const double scale = m.number_or("scale", 1.0);
    const double offset = m.number_or("offset", 0.0);
    CsvSeries s = read_csv_series(file, time_column, column);
    signal =
        make_time_series(std::move(s.times_s), std::move(s.values),
                         interp == "previous" ? Interpolation::kPrevious : Interpolation::kLinear);
    // The identity needs no wrapper, which also keeps the file's values bit for bit.
    if (scale != 1.0 || offset != 0.0) signal = make_scaled(signal, offset, scale, 0.0);
  } else {  // agc
    const double base = m.number("base");
    const double amplitude = m.number("amplitude");
    const double time_shift_s = m.number_or("time_shift_s", 0.0);
    std::filesystem::path file;
    if (m.has("file")) {
      file = m.path("file", "a signal CSV file");
      if (!is_existing_file(file)) {
        m.fail("file", "file '" + printable_excerpt(file.string(), 200) + "' does not exist");
      }
    } else {
      file = default_agc_signal_path();
      if (file.empty()) {
        throw ConfigError(m.file().string(), parent.key_path(key),
                          "type agc without `file:` needs the project's data folder, which this "
                          "program does not know; give `file:` (a CSV with columns time_s,r)");
      }
      if (!is_existing_file(file)) {
        throw ConfigError(m.file().string(), parent.key_path(key),
                          "the default AGC signal file '" + file.string() +
                              "' does not exist (data root '" + data_root().string() + "', " +
                              data_root_source() + "); give `file:` (a CSV with columns time_s,r)");
      }
    }
    CsvSeries s = read_csv_series(file, "time_s", "r");
    signal = make_scaled(
        make_time_series(std::move(s.times_s), std::move(s.values), Interpolation::kLinear), base,
        amplitude, time_shift_s);
  }
  m.finish();
  return signal;
}

}  // namespace farm::core
