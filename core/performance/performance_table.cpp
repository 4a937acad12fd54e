#include "core/performance/performance_table.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "core/config/config_error.h"
#include "core/config/input_file.h"

namespace farm::core {

namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

constexpr std::string_view kCsvMagic = "# farm-cosim rotor performance table v1";
constexpr std::string_view kCsvColumns = "pitch_deg,tsr,cp,ct,cq";

std::string line_where(int line) {
  return "line " + std::to_string(line);
}

// %.17g: the shortest printf format that round-trips every double.
std::string format_exact(double v) {
  std::array<char, 32> buf{};
  std::snprintf(buf.data(), buf.size(), "%.17g", v);
  return buf.data();
}

// Short form for error messages, where the user needs to recognise the number, not recover it.
std::string format_short(double v) {
  std::array<char, 32> buf{};
  std::snprintf(buf.data(), buf.size(), "%g", v);
  return buf.data();
}

std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::string lower_collapsed(std::string_view s) {
  std::string out;
  bool space = false;
  for (char c : trim(s)) {
    if (std::isspace(static_cast<unsigned char>(c)) != 0) {
      space = true;
      continue;
    }
    if (space && !out.empty()) out += ' ';
    space = false;
    out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

// Every line of the file, without line terminators (CRLF files written on Windows read the same).
std::vector<std::string> read_lines(const std::filesystem::path& file) {
  std::istringstream in(read_input_file(file, "a table file"));
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(std::move(line));
  }
  if (in.bad()) throw ConfigError(file.string(), "file", "read error");
  return lines;
}

// Parses one whole token as a finite double. from_chars, not strtod: it ignores the C locale
// (a German locale would otherwise stop at the '.') and it is exact.
double parse_number(std::string_view token, const std::filesystem::path& file, int line) {
  std::string_view body = token;
  if (body.size() > 1 && body.front() == '+' && body[1] != '-') body.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(body.data(), body.data() + body.size(), v);
  const std::string quoted = "\"" + printable_excerpt(token) + "\"";
  if (ec == std::errc::result_out_of_range) {
    throw ConfigError(file.string(), line_where(line),
                      "expected a finite number within double range, got " + quoted);
  }
  if (ec != std::errc() || end != body.data() + body.size()) {
    throw ConfigError(file.string(), line_where(line), "expected a number, got " + quoted);
  }
  if (!std::isfinite(v)) {
    throw ConfigError(file.string(), line_where(line), "expected a finite number, got " + quoted);
  }
  return v;
}

std::vector<std::string_view> split_whitespace(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i])) != 0) ++i;
    const std::size_t start = i;
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i])) == 0) ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

// Converts an axis read in degrees and checks it is strictly ascending in radians (two degree
// values one ulp apart can meet in radians, so the check is on what the surface will see).
std::vector<double> pitch_axis_rad(const std::vector<double>& deg,
                                   const std::filesystem::path& file, int line) {
  std::vector<double> rad(deg.size());
  for (std::size_t k = 0; k < deg.size(); ++k) {
    rad[k] = pitch_deg_to_rad(deg[k]);
    if (k > 0 && !(rad[k] > rad[k - 1])) {
      throw ConfigError(file.string(), line_where(line),
                        "expected strictly ascending pitch values, got " + format_short(deg[k]) +
                            " deg after " + format_short(deg[k - 1]) + " deg (values " +
                            std::to_string(k) + " and " + std::to_string(k + 1) + ")");
    }
  }
  return rad;
}

void check_tsr_axis(const std::vector<double>& tsr, const std::filesystem::path& file, int line) {
  for (std::size_t k = 0; k < tsr.size(); ++k) {
    if (!(tsr[k] > 0.0)) {
      throw ConfigError(file.string(), line_where(line),
                        "expected TSR values > 0, got " + format_short(tsr[k]) + " (value " +
                            std::to_string(k + 1) + ")");
    }
    if (k > 0 && !(tsr[k] > tsr[k - 1])) {
      throw ConfigError(file.string(), line_where(line),
                        "expected strictly ascending TSR values, got " + format_short(tsr[k]) +
                            " after " + format_short(tsr[k - 1]) + " (values " + std::to_string(k) +
                            " and " + std::to_string(k + 1) + ")");
    }
  }
}

// ---- ROSCO text format ------------------------------------------------------------------------

enum class RoscoSection { kPitch, kTsr, kWind, kPower, kThrust, kTorque, kCount };

struct SectionInfo {
  const char* key;    // what a header must contain (lower case, single spaces)
  const char* label;  // how errors name the section
};

constexpr std::array<SectionInfo, static_cast<std::size_t>(RoscoSection::kCount)> kSections{{
    {"pitch angle vector", "'# Pitch angle vector' line (deg)"},
    {"tsr vector", "'# TSR vector' line"},
    {"wind speed vector", "'# Wind speed vector' line (m/s)"},
    {"power coefficient", "'# Power coefficient' block"},
    {"thrust coefficient", "'# Thrust coefficient' block"},
    {"torque coefficient", "'# Torque coefficient' block"},
}};

struct DataRow {
  int line = 0;
  std::vector<double> values;
};

struct SectionData {
  int header_line = 0;  // 0: not found
  std::vector<DataRow> rows;
};

std::optional<RoscoSection> classify_header(std::string_view comment) {
  const std::string text = lower_collapsed(comment);
  for (std::size_t s = 0; s < kSections.size(); ++s) {
    if (text.find(kSections[s].key) != std::string::npos) return static_cast<RoscoSection>(s);
  }
  return std::nullopt;
}

// The single line of values that follows a vector header.
const DataRow& single_row(const SectionData& s, const SectionInfo& info,
                          const std::filesystem::path& file) {
  if (s.rows.empty()) {
    throw ConfigError(file.string(), line_where(s.header_line),
                      std::string("expected a line of values after the ") + info.label);
  }
  if (s.rows.size() > 1) {
    throw ConfigError(file.string(), line_where(s.rows[1].line),
                      std::string("expected the values of the ") + info.label +
                          " on one line, got a second data line");
  }
  return s.rows.front();
}

Eigen::MatrixXd block_matrix(const SectionData& s, const SectionInfo& info, std::size_t n_tsr,
                             std::size_t n_pitch, const std::filesystem::path& file) {
  for (const DataRow& row : s.rows) {
    if (row.values.size() != n_pitch) {
      throw ConfigError(file.string(), line_where(row.line),
                        "expected " + std::to_string(n_pitch) + " pitch values (one per pitch " +
                            "angle) in this row of the " + info.label + ", got " +
                            std::to_string(row.values.size()));
    }
  }
  if (s.rows.size() != n_tsr) {
    throw ConfigError(file.string(), line_where(s.header_line),
                      "expected " + std::to_string(n_tsr) + " TSR rows in the " + info.label +
                          ", got " + std::to_string(s.rows.size()));
  }
  Eigen::MatrixXd m(static_cast<Eigen::Index>(n_tsr), static_cast<Eigen::Index>(n_pitch));
  for (std::size_t i = 0; i < n_tsr; ++i) {
    for (std::size_t j = 0; j < n_pitch; ++j) {
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = s.rows[i].values[j];
    }
  }
  return m;
}

// ---- project CSV ------------------------------------------------------------------------------

std::vector<std::string_view> split_commas(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = s.find(',', start);
    out.push_back(trim(s.substr(start, comma == std::string_view::npos ? s.npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string one_line(const std::string& s) {
  std::string out = s;
  std::replace_if(
      out.begin(), out.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  return out;
}

// Coefficients a rotor can have: Cp at most the Betz limit 16/27 (momentum theory for an ideal
// actuator disc), Ct at most 3 (tables reach about 1.7 in the turbulent-wake state). A value
// past these is a units or column mix-up, reported here rather than as a trim failure later.
void check_physical_coefficients(const PerformanceTable& t, const std::filesystem::path& file) {
  constexpr double kBetzCp = 16.0 / 27.0;
  constexpr double kMaxCt = 3.0;
  for (Eigen::Index r = 0; r < t.cp.rows(); ++r) {
    for (Eigen::Index c = 0; c < t.cp.cols(); ++c) {
      const std::string at = " at TSR " + format_short(t.tsr[r]) + ", pitch " +
                             format_short(pitch_rad_to_deg(t.pitch_rad[c])) + " deg";
      if (t.cp(r, c) > kBetzCp)
        throw ConfigError(
            file.string(), "power coefficient",
            "expected Cp <= 16/27 = 0.593 (the Betz limit), got " + format_short(t.cp(r, c)) + at);
      if (t.ct(r, c) > kMaxCt)
        throw ConfigError(file.string(), "thrust coefficient",
                          "expected Ct <= 3, got " + format_short(t.ct(r, c)) + at);
    }
  }
}

}  // namespace

double pitch_deg_to_rad(double pitch_deg) {
  return pitch_deg * kRadPerDeg;
}

double pitch_rad_to_deg(double pitch_rad) {
  const double d0 = pitch_rad * kDegPerRad;
  if (!std::isfinite(d0)) return d0;
  // First the 15-digit decimal near d0: it recovers the value as a person wrote it ("0.75"
  // rather than a neighbour that also maps back), so converted files stay readable.
  std::array<char, 32> buf{};
  std::snprintf(buf.data(), buf.size(), "%.15g", d0);
  double nice = d0;
  (void)std::from_chars(buf.data(), buf.data() + std::char_traits<char>::length(buf.data()), nice);
  if (pitch_deg_to_rad(nice) == pitch_rad) return nice;
  // Then d0 and its neighbours: the rounding of the two multiplications keeps the preimage within
  // a few ulps of d0.
  double best = d0;
  double best_err = std::abs(pitch_deg_to_rad(d0) - pitch_rad);
  double up = d0;
  double down = d0;
  for (int k = 0; k <= 16 && best_err != 0.0; ++k) {
    for (double c : {up, down}) {
      const double err = std::abs(pitch_deg_to_rad(c) - pitch_rad);
      if (err < best_err) {
        best = c;
        best_err = err;
      }
    }
    up = std::nextafter(up, std::numeric_limits<double>::infinity());
    down = std::nextafter(down, -std::numeric_limits<double>::infinity());
  }
  return best;
}

void check_performance_table(const PerformanceTable& t) {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("PerformanceTable: " + what);
  };
  if (t.pitch_rad.size() < 2) fail("expected at least 2 pitch values");
  if (t.tsr.size() < 2) fail("expected at least 2 TSR values");
  for (std::size_t k = 0; k < t.pitch_rad.size(); ++k) {
    if (!std::isfinite(t.pitch_rad[k]))
      fail("pitch value " + std::to_string(k + 1) + " is not finite");
    if (k > 0 && !(t.pitch_rad[k] > t.pitch_rad[k - 1]))
      fail("pitch values are not strictly ascending");
  }
  for (std::size_t k = 0; k < t.tsr.size(); ++k) {
    if (!std::isfinite(t.tsr[k]) || !(t.tsr[k] > 0.0)) fail("TSR values must be finite and > 0");
    if (k > 0 && !(t.tsr[k] > t.tsr[k - 1])) fail("TSR values are not strictly ascending");
  }
  if (!std::isfinite(t.reference_wind_m_s) || t.reference_wind_m_s < 0.0) {
    fail("reference_wind_m_s must be finite and >= 0");
  }
  const auto rows = static_cast<Eigen::Index>(t.tsr.size());
  const auto cols = static_cast<Eigen::Index>(t.pitch_rad.size());
  const std::array<std::pair<const Eigen::MatrixXd*, const char*>, 3> mats{
      {{&t.cp, "cp"}, {&t.ct, "ct"}, {&t.cq, "cq"}}};
  for (const auto& [m, name] : mats) {
    if (m->rows() != rows || m->cols() != cols) {
      fail(std::string(name) + " is " + std::to_string(m->rows()) + " x " +
           std::to_string(m->cols()) + ", expected " + std::to_string(rows) + " TSR rows x " +
           std::to_string(cols) + " pitch columns");
    }
    if (!m->allFinite()) fail(std::string(name) + " has a non-finite value");
  }
}

PerformanceTable read_rosco_performance(const std::filesystem::path& file) {
  const std::vector<std::string> lines = read_lines(file);
  std::array<SectionData, kSections.size()> sections;
  SectionData* current = nullptr;

  for (std::size_t n = 0; n < lines.size(); ++n) {
    const int line = static_cast<int>(n) + 1;
    const std::string_view text = trim(lines[n]);
    if (text.empty()) continue;
    if (text.front() == '#') {
      // Comment lines that name no section (titles, notes) leave the current section open.
      const std::optional<RoscoSection> s = classify_header(text.substr(1));
      if (!s) continue;
      SectionData& data = sections[static_cast<std::size_t>(*s)];
      const SectionInfo& info = kSections[static_cast<std::size_t>(*s)];
      if (data.header_line != 0) {
        throw ConfigError(file.string(), line_where(line),
                          std::string("expected one ") + info.label + ", got a second one (the " +
                              "first is at line " + std::to_string(data.header_line) + ")");
      }
      data.header_line = line;
      current = &data;
      continue;
    }
    if (current == nullptr) {
      throw ConfigError(file.string(), line_where(line),
                        "expected a section header such as '# Pitch angle vector' before data");
    }
    DataRow row;
    row.line = line;
    for (std::string_view token : split_whitespace(text)) {
      row.values.push_back(parse_number(token, file, line));
    }
    current->rows.push_back(std::move(row));
  }

  // Missing sections first: a dropped header would otherwise show up as a confusing row count in
  // the block above it.
  const int last_line = std::max<int>(1, static_cast<int>(lines.size()));
  for (std::size_t s = 0; s < kSections.size(); ++s) {
    if (sections[s].header_line == 0) {
      throw ConfigError(file.string(), line_where(last_line),
                        std::string("expected a ") + kSections[s].label +
                            ", none found before the end of the file");
    }
  }

  const auto section = [&](RoscoSection s) -> const SectionData& {
    return sections[static_cast<std::size_t>(s)];
  };
  const auto info = [](RoscoSection s) -> const SectionInfo& {
    return kSections[static_cast<std::size_t>(s)];
  };

  PerformanceTable t;
  t.source = file.string();

  const DataRow& pitch_row =
      single_row(section(RoscoSection::kPitch), info(RoscoSection::kPitch), file);
  if (pitch_row.values.size() < 2) {
    throw ConfigError(
        file.string(), line_where(pitch_row.line),
        "expected at least 2 pitch values, got " + std::to_string(pitch_row.values.size()));
  }
  t.pitch_rad = pitch_axis_rad(pitch_row.values, file, pitch_row.line);

  const DataRow& tsr_row = single_row(section(RoscoSection::kTsr), info(RoscoSection::kTsr), file);
  if (tsr_row.values.size() < 2) {
    throw ConfigError(
        file.string(), line_where(tsr_row.line),
        "expected at least 2 TSR values, got " + std::to_string(tsr_row.values.size()));
  }
  check_tsr_axis(tsr_row.values, file, tsr_row.line);
  t.tsr = tsr_row.values;

  const DataRow& wind_row =
      single_row(section(RoscoSection::kWind), info(RoscoSection::kWind), file);
  if (wind_row.values.size() != 1) {
    throw ConfigError(file.string(), line_where(wind_row.line),
                      "expected 1 wind speed value (tables over several wind speeds are not "
                      "supported), got " +
                          std::to_string(wind_row.values.size()));
  }
  if (!(wind_row.values[0] > 0.0)) {
    throw ConfigError(file.string(), line_where(wind_row.line),
                      "expected a wind speed > 0 m/s, got " + format_short(wind_row.values[0]));
  }
  t.reference_wind_m_s = wind_row.values[0];

  const std::size_t nt = t.tsr.size();
  const std::size_t np = t.pitch_rad.size();
  t.cp = block_matrix(section(RoscoSection::kPower), info(RoscoSection::kPower), nt, np, file);
  t.ct = block_matrix(section(RoscoSection::kThrust), info(RoscoSection::kThrust), nt, np, file);
  t.cq = block_matrix(section(RoscoSection::kTorque), info(RoscoSection::kTorque), nt, np, file);
  check_physical_coefficients(t, file);
  return t;
}

PerformanceTable read_performance_csv(const std::filesystem::path& file) {
  const std::vector<std::string> lines = read_lines(file);
  const auto fail = [&](int line, const std::string& expected) {
    throw ConfigError(file.string(), line_where(line), expected);
  };
  if (lines.empty() || trim(lines[0]) != kCsvMagic) {
    fail(1, "expected the first line '" + std::string(kCsvMagic) + "'" +
                (lines.empty() ? std::string(", got an empty file")
                               : ", got '" + std::string(trim(lines[0])) + "'"));
  }

  PerformanceTable t;
  int source_line = 0;
  int wind_line = 0;
  int size_line = 0;
  std::size_t np = 0;
  std::size_t nt = 0;
  std::size_t n = 1;

  // Header: '#' lines up to the column row. Keys are recognised only here; other comments pass.
  static const std::regex kSizeLine(
      R"(pitch:\s*(\d{1,9})\s+values,\s*deg;\s*tsr:\s*(\d{1,9})\s+values)");
  for (; n < lines.size(); ++n) {
    const int line = static_cast<int>(n) + 1;
    const std::string_view text = trim(lines[n]);
    if (text.empty()) continue;
    if (text.front() != '#') break;
    const std::string_view body = trim(text.substr(1));
    const auto once = [&](int& seen, const char* key) {
      if (seen != 0) {
        fail(line, std::string("expected one '# ") + key + ":' line, got a second one (the first " +
                       "is at line " + std::to_string(seen) + ")");
      }
      seen = line;
    };
    if (body.starts_with("source:")) {
      once(source_line, "source");
      // The source text as written after "# source: ", so it reads back as it was written.
      const std::string_view raw = lines[n];
      const std::size_t colon = raw.find(':');
      std::string_view value = raw.substr(colon + 1);
      if (!value.empty() && value.front() == ' ') value.remove_prefix(1);
      t.source = std::string(value);
    } else if (body.starts_with("reference_wind_m_s:")) {
      once(wind_line, "reference_wind_m_s");
      const std::string_view value =
          trim(body.substr(std::string_view("reference_wind_m_s:").size()));
      t.reference_wind_m_s = parse_number(value, file, line);
      if (t.reference_wind_m_s < 0.0) fail(line, "expected reference_wind_m_s >= 0 (0: unknown)");
    } else if (body.starts_with("pitch:")) {
      once(size_line, "pitch");
      std::cmatch m;
      if (!std::regex_match(body.begin(), body.end(), m, kSizeLine)) {
        fail(line,
             "expected '# pitch: N values, deg; tsr: M values', got '" + std::string(text) + "'");
      }
      np = std::stoul(m[1].str());
      nt = std::stoul(m[2].str());
      if (np < 2 || nt < 2) fail(line, "expected at least 2 pitch and 2 TSR values");
      // Checked before anything is sized from these counts, so a typo cannot ask for terabytes.
      if (np * nt > lines.size()) {
        fail(line, "expected at most " + std::to_string(lines.size()) + " nodes (one per line of " +
                       "this file), got " + std::to_string(np) + " x " + std::to_string(nt));
      }
    }
  }

  const int header_line = static_cast<int>(n) + 1;
  if (n >= lines.size()) {
    fail(static_cast<int>(lines.size()),
         "expected the column header '" + std::string(kCsvColumns) + "', reached the end of file");
  }
  if (source_line == 0)
    fail(header_line, "expected a '# source: ...' line before the column header");
  if (wind_line == 0) {
    fail(header_line, "expected a '# reference_wind_m_s: ...' line before the column header");
  }
  if (size_line == 0) {
    fail(header_line,
         "expected a '# pitch: N values, deg; tsr: M values' line before the column header");
  }
  {
    std::string columns;
    for (std::string_view c : split_commas(lines[n])) columns += std::string(c) + ",";
    columns.pop_back();
    if (columns != kCsvColumns) {
      fail(header_line, "expected the column header '" + std::string(kCsvColumns) + "', got '" +
                            std::string(trim(lines[n])) + "'");
    }
  }
  ++n;

  // Rows in TSR-major order: row k is node (tsr index k / np, pitch index k % np).
  const std::size_t expected_rows = np * nt;
  std::vector<double> pitch_deg(np);
  t.tsr.assign(nt, 0.0);
  t.cp.resize(static_cast<Eigen::Index>(nt), static_cast<Eigen::Index>(np));
  t.ct.resizeLike(t.cp);
  t.cq.resizeLike(t.cp);
  std::size_t k = 0;
  for (; n < lines.size(); ++n) {
    const int line = static_cast<int>(n) + 1;
    const std::string_view text = trim(lines[n]);
    if (text.empty() || text.front() == '#') continue;
    if (k >= expected_rows) {
      fail(line, "expected " + std::to_string(np) + " x " + std::to_string(nt) + " = " +
                     std::to_string(expected_rows) + " data rows (header line " +
                     std::to_string(size_line) + "), got more");
    }
    const std::vector<std::string_view> fields = split_commas(text);
    if (fields.size() != 5) {
      fail(line, "expected 5 comma-separated values (" + std::string(kCsvColumns) + "), got " +
                     std::to_string(fields.size()));
    }
    std::array<double, 5> v{};
    for (std::size_t f = 0; f < 5; ++f) v[f] = parse_number(fields[f], file, line);
    const std::size_t i = k / np;
    const std::size_t j = k % np;
    if (i == 0) {
      pitch_deg[j] = v[0];
    } else if (v[0] != pitch_deg[j]) {
      fail(line, "expected pitch_deg " + format_exact(pitch_deg[j]) + " (pitch value " +
                     std::to_string(j + 1) + " of " + std::to_string(np) + " for TSR value " +
                     std::to_string(i + 1) + ", rows in TSR-major order), got " +
                     format_exact(v[0]));
    }
    if (j == 0) {
      t.tsr[i] = v[1];
      if (!(v[1] > 0.0)) fail(line, "expected tsr > 0, got " + format_short(v[1]));
      if (i > 0 && !(v[1] > t.tsr[i - 1])) {
        fail(line, "expected tsr strictly ascending between TSR groups, got " + format_short(v[1]) +
                       " after " + format_short(t.tsr[i - 1]));
      }
    } else if (v[1] != t.tsr[i]) {
      fail(line, "expected tsr " + format_exact(t.tsr[i]) + " (the same TSR for all " +
                     std::to_string(np) + " pitch values of a group), got " + format_exact(v[1]));
    }
    if (i == 0) {
      if (j > 0 && !(pitch_deg_to_rad(v[0]) > pitch_deg_to_rad(pitch_deg[j - 1]))) {
        fail(line, "expected pitch_deg strictly ascending within a TSR group, got " +
                       format_short(v[0]) + " after " + format_short(pitch_deg[j - 1]));
      }
    }
    const auto r = static_cast<Eigen::Index>(i);
    const auto c = static_cast<Eigen::Index>(j);
    t.cp(r, c) = v[2];
    t.ct(r, c) = v[3];
    t.cq(r, c) = v[4];
    ++k;
  }
  if (k < expected_rows) {
    fail(std::max<int>(1, static_cast<int>(lines.size())),
         "expected " + std::to_string(np) + " x " + std::to_string(nt) + " = " +
             std::to_string(expected_rows) + " data rows (header line " +
             std::to_string(size_line) + "), got " + std::to_string(k) +
             " before the end of the file");
  }
  t.pitch_rad.resize(np);
  std::transform(pitch_deg.begin(), pitch_deg.end(), t.pitch_rad.begin(), pitch_deg_to_rad);
  check_physical_coefficients(t, file);
  return t;
}

void write_performance_csv(const PerformanceTable& t, const std::filesystem::path& file) {
  check_performance_table(t);
  std::string out;
  out.reserve(128 + t.pitch_rad.size() * t.tsr.size() * 96);
  out += kCsvMagic;
  out += "\n# source: " + one_line(t.source) + "\n";
  out += "# reference_wind_m_s: " + format_exact(t.reference_wind_m_s) + "\n";
  out += "# pitch: " + std::to_string(t.pitch_rad.size()) +
         " values, deg; tsr: " + std::to_string(t.tsr.size()) + " values\n";
  out += kCsvColumns;
  out += '\n';
  std::vector<std::string> pitch_text(t.pitch_rad.size());
  for (std::size_t j = 0; j < pitch_text.size(); ++j) {
    pitch_text[j] = format_exact(pitch_rad_to_deg(t.pitch_rad[j]));
  }
  for (std::size_t i = 0; i < t.tsr.size(); ++i) {
    const std::string tsr_text = format_exact(t.tsr[i]);
    for (std::size_t j = 0; j < t.pitch_rad.size(); ++j) {
      const auto r = static_cast<Eigen::Index>(i);
      const auto c = static_cast<Eigen::Index>(j);
      out += pitch_text[j] + ',' + tsr_text + ',' + format_exact(t.cp(r, c)) + ',' +
             format_exact(t.ct(r, c)) + ',' + format_exact(t.cq(r, c)) + '\n';
    }
  }
  std::ofstream os(file, std::ios::binary | std::ios::trunc);
  if (!os) throw std::runtime_error(file.string() + ": cannot be opened for writing");
  os.write(out.data(), static_cast<std::streamsize>(out.size()));
  os.close();
  if (!os) throw std::runtime_error(file.string() + ": write failed");
}

void import_rosco_performance(const std::filesystem::path& rosco_file,
                              const std::filesystem::path& out_csv,
                              const std::string& source_note) {
  PerformanceTable t = read_rosco_performance(rosco_file);
  const std::string converted = "converted from " + rosco_file.string();
  t.source = source_note.empty() ? converted : source_note + "; " + converted;
  write_performance_csv(t, out_csv);
}

}  // namespace farm::core
