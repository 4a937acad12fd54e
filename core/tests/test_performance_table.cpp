// Reading and writing rotor performance tables: the three real ROSCO tables, the project CSV
// round trip, and one ConfigError per kind of malformed input (file, line and expectation).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/config/config_error.h"
#include "core/performance/performance_table.h"
#include "scratch_dir.h"

namespace farm::core {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

fs::path rosco_file(const std::string& turbine) {
  return fs::path(FARM_SOURCE_DIR) / "tests" / "data" / "rosco" / ("Cp_Ct_Cq." + turbine + ".txt");
}

std::vector<std::string> read_lines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

void write_lines(const fs::path& file, const std::vector<std::string>& lines,
                 const std::string& eol = "\n") {
  std::ofstream out(file, std::ios::binary);
  for (const std::string& l : lines) out << l << eol;
}

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

std::string join(const std::vector<std::string>& t) {
  std::string out;
  for (const std::string& s : t) out += s + "   ";
  return out;
}

// The DTU table with line `line` (1-based) replaced by `f(tokens of that line)`.
fs::path mutated_dtu(const fs::path& dir, int line,
                     const std::function<void(std::vector<std::string>&)>& f) {
  std::vector<std::string> lines = read_lines(rosco_file("DTU10MW"));
  std::vector<std::string> t = tokens(lines.at(static_cast<std::size_t>(line - 1)));
  f(t);
  lines[static_cast<std::size_t>(line - 1)] = join(t);
  const fs::path out = dir / "Cp_Ct_Cq.mutated.txt";
  write_lines(out, lines);
  return out;
}

template <typename Reader>
ConfigError expect_config_error(Reader read, const fs::path& file) {
  try {
    read(file);
  } catch (const ConfigError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr(file.string()));
    EXPECT_EQ(e.file(), file.string());
    return e;
  }
  ADD_FAILURE() << "no ConfigError for " << file;
  return ConfigError("", "", "");
}

ConfigError rosco_error(const fs::path& file) {
  return expect_config_error([](const fs::path& f) { read_rosco_performance(f); }, file);
}
ConfigError csv_error(const fs::path& file) {
  return expect_config_error([](const fs::path& f) { read_performance_csv(f); }, file);
}

std::uint64_t bits(double v) {
  return std::bit_cast<std::uint64_t>(v);
}

void expect_bit_equal(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(bits(a[k]), bits(b[k])) << "index " << k;
}

void expect_bit_equal(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.cols(), b.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      EXPECT_EQ(bits(a(i, j)), bits(b(i, j))) << "(" << i << ", " << j << ")";
    }
  }
}

void expect_bit_equal(const PerformanceTable& a, const PerformanceTable& b) {
  expect_bit_equal(a.pitch_rad, b.pitch_rad);
  expect_bit_equal(a.tsr, b.tsr);
  EXPECT_EQ(bits(a.reference_wind_m_s), bits(b.reference_wind_m_s));
  expect_bit_equal(a.cp, b.cp);
  expect_bit_equal(a.ct, b.ct);
  expect_bit_equal(a.cq, b.cq);
  EXPECT_EQ(a.source, b.source);
}

// ---- the real ROSCO tables --------------------------------------------------------------------

TEST(PerformanceTableRosco, ReadsDtu10mwSizesAndKnownValues) {
  const PerformanceTable t = read_rosco_performance(rosco_file("DTU10MW"));
  ASSERT_EQ(t.pitch_rad.size(), 104u);
  ASSERT_EQ(t.tsr.size(), 48u);
  ASSERT_EQ(t.cp.rows(), 48);
  ASSERT_EQ(t.cp.cols(), 104);
  ASSERT_EQ(t.ct.rows(), 48);
  ASSERT_EQ(t.cq.cols(), 104);
  EXPECT_EQ(t.pitch_rad.front(), pitch_deg_to_rad(-1.0));
  EXPECT_EQ(t.pitch_rad.back(), pitch_deg_to_rad(24.75));
  EXPECT_NEAR(t.pitch_rad.front(), -0.017453292519943295, 1e-18);
  EXPECT_EQ(t.tsr.front(), 3.0);
  EXPECT_EQ(t.tsr.back(), 14.75);
  EXPECT_EQ(t.reference_wind_m_s, 11.4);
  // First value of each block (pitch -1 deg, TSR 3) and the last one (24.75 deg, TSR 14.75).
  EXPECT_EQ(t.cp(0, 0), 0.090725);
  EXPECT_EQ(t.ct(0, 0), 0.193667);
  EXPECT_EQ(t.cq(0, 0), 0.030271);
  EXPECT_EQ(t.cp(47, 103), -4.702178);
  EXPECT_EQ(t.cq(47, 103), -0.319095);
  // Row 8 (line 20) of the power block: first and last values.
  EXPECT_EQ(t.cp(7, 0), 0.317616);
  EXPECT_EQ(t.cp(7, 103), -0.107391);
  EXPECT_EQ(t.source, rosco_file("DTU10MW").string());

  Eigen::Index i = 0;
  Eigen::Index j = 0;
  EXPECT_DOUBLE_EQ(t.cp.maxCoeff(&i, &j), 0.470403);
  EXPECT_EQ(t.tsr[static_cast<std::size_t>(i)], 8.0);
  EXPECT_EQ(t.pitch_rad[static_cast<std::size_t>(j)], pitch_deg_to_rad(0.75));
}

TEST(PerformanceTableRosco, ReadsNrel5mw) {
  const PerformanceTable t = read_rosco_performance(rosco_file("NREL5MW"));
  ASSERT_EQ(t.pitch_rad.size(), 36u);
  ASSERT_EQ(t.tsr.size(), 26u);
  EXPECT_EQ(t.pitch_rad.front(), pitch_deg_to_rad(-5.0));
  EXPECT_EQ(t.pitch_rad.back(), pitch_deg_to_rad(30.0));
  EXPECT_EQ(t.tsr.front(), 2.0);
  EXPECT_EQ(t.tsr.back(), 14.5);
  EXPECT_EQ(t.reference_wind_m_s, 11.4);
  EXPECT_EQ(t.cp(0, 0), 0.006673);
  EXPECT_EQ(t.ct(0, 0), 0.128717);
  EXPECT_EQ(t.cq(0, 0), 0.00334);
  Eigen::Index i = 0;
  Eigen::Index j = 0;
  EXPECT_DOUBLE_EQ(t.cp.maxCoeff(&i, &j), 0.465861);
  EXPECT_EQ(t.tsr[static_cast<std::size_t>(i)], 7.5);
  EXPECT_EQ(t.pitch_rad[static_cast<std::size_t>(j)], pitch_deg_to_rad(0.0));
}

TEST(PerformanceTableRosco, ReadsIea15mw) {
  const PerformanceTable t = read_rosco_performance(rosco_file("IEA15MW"));
  ASSERT_EQ(t.pitch_rad.size(), 36u);
  ASSERT_EQ(t.tsr.size(), 26u);
  EXPECT_EQ(t.reference_wind_m_s, 10.74);
  EXPECT_EQ(t.cp(0, 0), 0.007251);
  EXPECT_EQ(t.ct(0, 0), 0.069339);
  EXPECT_EQ(t.cq(0, 0), 0.003634);
  Eigen::Index i = 0;
  Eigen::Index j = 0;
  EXPECT_DOUBLE_EQ(t.cp.maxCoeff(&i, &j), 0.47036);
  EXPECT_EQ(t.tsr[static_cast<std::size_t>(i)], 8.5);
  EXPECT_EQ(t.pitch_rad[static_cast<std::size_t>(j)], pitch_deg_to_rad(-1.0));
}

// Cq = Cp / lambda by definition; ROSCO writes both rounded to 6 decimals from separately
// computed loads, so they agree to a few parts per thousand. A swapped or transposed block fails.
TEST(PerformanceTableRosco, TorqueCoefficientIsPowerCoefficientOverTsr) {
  for (const char* turbine : {"DTU10MW", "NREL5MW", "IEA15MW"}) {
    SCOPED_TRACE(turbine);
    const PerformanceTable t = read_rosco_performance(rosco_file(turbine));
    for (Eigen::Index i = 0; i < t.cp.rows(); ++i) {
      for (Eigen::Index j = 0; j < t.cp.cols(); ++j) {
        const double expected = t.cp(i, j) / t.tsr[static_cast<std::size_t>(i)];
        ASSERT_NEAR(t.cq(i, j), expected, 1e-3 + 3e-3 * std::abs(expected))
            << "TSR row " << i << ", pitch column " << j;
      }
    }
  }
}

TEST(PerformanceTableRosco, FindsSectionsByHeaderTextNotLineNumbers) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  std::vector<std::string> lines = read_lines(rosco_file("DTU10MW"));
  // Extra notes and blank lines shift every section; headers in other spacing and case.
  lines.insert(lines.begin() + 2, {"# a note from the user", "", "#"});
  for (std::string& l : lines) {
    if (l.find("Thrust coefficient") != std::string::npos) l = "#Thrust    COEFFICIENT";
  }
  lines.insert(lines.begin() + 20, "# a comment inside the power block");
  const fs::path edited = dir / "edited.txt";
  write_lines(edited, lines, "\r\n");  // and Windows line ends

  PerformanceTable a = read_rosco_performance(rosco_file("DTU10MW"));
  PerformanceTable b = read_rosco_performance(edited);
  b.source = a.source;
  expect_bit_equal(a, b);
}

// ---- project CSV ------------------------------------------------------------------------------

TEST(PerformanceTableCsv, RoscoToCsvRoundTripIsBitExact) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  for (const char* turbine : {"DTU10MW", "NREL5MW", "IEA15MW"}) {
    SCOPED_TRACE(turbine);
    const fs::path csv = dir / (std::string(turbine) + "_performance.csv");
    import_rosco_performance(rosco_file(turbine), csv, "NREL/ROSCO (Apache-2.0)");
    PerformanceTable original = read_rosco_performance(rosco_file(turbine));
    const PerformanceTable back = read_performance_csv(csv);
    EXPECT_EQ(back.source,
              "NREL/ROSCO (Apache-2.0); converted from " + rosco_file(turbine).string());
    original.source = back.source;
    expect_bit_equal(original, back);
  }
}

// The ROSCO values have 6 decimals, which any 15-digit format would keep; full-precision doubles
// need all 17 digits.
TEST(PerformanceTableCsv, FullPrecisionValuesRoundTripBitExact) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PerformanceTable t;
  for (int j = 0; j < 7; ++j) t.pitch_rad.push_back(pitch_deg_to_rad(-3.0 + 4.1 * j + u(rng)));
  for (int i = 0; i < 5; ++i) t.tsr.push_back(1.0 / 3.0 + 1.7 * i + 0.1 * u(rng));
  t.reference_wind_m_s = 11.4 / 3.0;
  t.cp = Eigen::MatrixXd::NullaryExpr(5, 7, [&] { return u(rng) / 7.0; });
  t.ct = Eigen::MatrixXd::NullaryExpr(5, 7, [&] { return 1e-300 * u(rng); });
  t.cq = Eigen::MatrixXd::NullaryExpr(5, 7, [&] { return 1e300 * u(rng); });
  t.cq(0, 0) = -0.0;
  t.source = "synthetic: 17 digits, tiny and huge values, -0";
  const fs::path csv = dir / "synthetic.csv";
  write_performance_csv(t, csv);
  expect_bit_equal(t, read_performance_csv(csv));
}

TEST(PerformanceTableCsv, WriteReadWriteGivesTheSameBytes) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  const fs::path first = dir / "first.csv";
  const fs::path second = dir / "second.csv";
  import_rosco_performance(rosco_file("DTU10MW"), first, "");
  write_performance_csv(read_performance_csv(first), second);
  EXPECT_EQ(read_lines(first), read_lines(second));
}

TEST(PerformanceTableCsv, HeaderAndRowLayout) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  const fs::path csv = dir / "dtu.csv";
  import_rosco_performance(rosco_file("DTU10MW"), csv, "NREL/ROSCO Tune_Cases\nDTU10MW");
  const std::vector<std::string> lines = read_lines(csv);
  ASSERT_EQ(lines.size(), 5u + 104u * 48u);
  EXPECT_EQ(lines[0], "# farm-cosim rotor performance table v1");
  // A line break in the note must not break the one-line header.
  EXPECT_EQ(lines[1], "# source: NREL/ROSCO Tune_Cases DTU10MW; converted from " +
                          rosco_file("DTU10MW").string());
  EXPECT_EQ(lines[2], "# reference_wind_m_s: 11.4");
  EXPECT_EQ(lines[3], "# pitch: 104 values, deg; tsr: 48 values");
  EXPECT_EQ(lines[4], "pitch_deg,tsr,cp,ct,cq");
  // TSR-major: pitch varies fastest, as in a ROSCO row; degrees as written in the ROSCO file.
  EXPECT_EQ(lines[5], "-1,3,0.090725,0.19366700000000001,0.030270999999999999");
  EXPECT_THAT(lines[6], ::testing::StartsWith("-0.75,3,"));
  EXPECT_THAT(lines[5 + 103], ::testing::StartsWith("24.75,3,"));
  EXPECT_THAT(lines[5 + 104], ::testing::StartsWith("-1,3.25,"));
}

// The CSV stores degrees; the pitch read back must be the same radians bit for bit.
TEST(PerformanceTableCsv, PitchDegreesToRadiansRoundTripsExactly) {
  std::vector<double> degrees;
  for (int k = -9000; k <= 9000; ++k) degrees.push_back(k / 100.0);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> any(-90.0, 90.0);
  for (int k = 0; k < 200000; ++k) degrees.push_back(any(rng));
  int not_nice = 0;
  for (double d : degrees) {
    const double r = pitch_deg_to_rad(d);
    ASSERT_EQ(bits(pitch_deg_to_rad(pitch_rad_to_deg(r))), bits(r)) << "deg " << d;
  }
  // Degrees as a person writes them come back as written.
  for (int k = -400; k <= 1200; ++k) {
    const double d = k * 0.25;
    if (pitch_rad_to_deg(pitch_deg_to_rad(d)) != d) ++not_nice;
  }
  EXPECT_EQ(not_nice, 0);
}

// ---- malformed ROSCO files: one ConfigError each, naming file, line and expectation -----------

TEST(PerformanceTableRoscoErrors, MissingFile) {
  const test::ScratchDir scratch("perf");
  const fs::path missing = scratch.path() / "Cp_Ct_Cq.nothere.txt";
  const ConfigError e = rosco_error(missing);
  EXPECT_EQ(e.where(), "file");
  EXPECT_THAT(e.what(), HasSubstr("does not exist"));
}

TEST(PerformanceTableRoscoErrors, DirectoryInsteadOfFile) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  const ConfigError e = rosco_error(dir);
  EXPECT_EQ(e.where(), "file");
  EXPECT_THAT(e.what(), HasSubstr("is a directory"));
}

TEST(PerformanceTableRoscoErrors, MissingThrustBlockIsNamed) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  std::vector<std::string> lines = read_lines(rosco_file("DTU10MW"));
  ASSERT_EQ(lines[62], "#  Thrust coefficient");
  ASSERT_EQ(lines[114], "# Torque coefficient");
  lines.erase(lines.begin() + 62, lines.begin() + 114);  // header, rows and blank lines
  const fs::path file = dir / "no_thrust.txt";
  write_lines(file, lines);
  const ConfigError e = rosco_error(file);
  EXPECT_EQ(e.where(), "line 113");  // the end of the file, where the search gave up
  EXPECT_THAT(e.what(), HasSubstr("Thrust coefficient' block"));
  EXPECT_THAT(e.what(), HasSubstr("none found"));
}

TEST(PerformanceTableRoscoErrors, MissingThrustHeaderOnlyIsNamed) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  std::vector<std::string> lines = read_lines(rosco_file("DTU10MW"));
  lines.erase(lines.begin() + 62);  // its rows now run on from the power block
  const fs::path file = dir / "no_thrust_header.txt";
  write_lines(file, lines);
  EXPECT_THAT(rosco_error(file).what(), HasSubstr("expected a '# Thrust coefficient' block"));
}

TEST(PerformanceTableRoscoErrors, MissingRowInThrustBlock) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  std::vector<std::string> lines = read_lines(rosco_file("DTU10MW"));
  lines.erase(lines.begin() + 69);  // line 70, TSR row 6 of the thrust block
  const fs::path file = dir / "short_block.txt";
  write_lines(file, lines);
  const ConfigError e = rosco_error(file);
  EXPECT_EQ(e.where(), "line 63");  // the block's header
  EXPECT_THAT(e.what(), HasSubstr("expected 48 TSR rows in the '# Thrust coefficient' block"));
  EXPECT_THAT(e.what(), HasSubstr("got 47"));
}

TEST(PerformanceTableRoscoErrors, ExtraRowInPowerBlock) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  std::vector<std::string> lines = read_lines(rosco_file("DTU10MW"));
  lines.insert(lines.begin() + 20, lines[20]);
  const fs::path file = dir / "long_block.txt";
  write_lines(file, lines);
  const ConfigError e = rosco_error(file);
  EXPECT_EQ(e.where(), "line 11");
  EXPECT_THAT(e.what(), HasSubstr("expected 48 TSR rows in the '# Power coefficient' block"));
  EXPECT_THAT(e.what(), HasSubstr("got 49"));
}

TEST(PerformanceTableRoscoErrors, MissingValueInOneRow) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  const fs::path file = mutated_dtu(dir, 14, [](auto& t) { t.erase(t.begin() + 50); });
  const ConfigError e = rosco_error(file);
  EXPECT_EQ(e.where(), "line 14");
  EXPECT_THAT(e.what(), HasSubstr("expected 104 pitch values"));
  EXPECT_THAT(e.what(), HasSubstr("got 103"));
}

TEST(PerformanceTableRoscoErrors, NonNumericCellIsQuoted) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  const fs::path file = mutated_dtu(dir, 90, [](auto& t) { t[17] = "abc"; });
  const ConfigError e = rosco_error(file);
  EXPECT_EQ(e.where(), "line 90");
  EXPECT_THAT(e.what(), HasSubstr("expected a number, got \"abc\""));
}

TEST(PerformanceTableRoscoErrors, NumberWithTrailingGarbageIsQuoted) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  const fs::path file = mutated_dtu(dir, 120, [](auto& t) { t[3] = "0.25x"; });
  const ConfigError e = rosco_error(file);
  EXPECT_EQ(e.where(), "line 120");
  EXPECT_THAT(e.what(), HasSubstr("expected a number, got \"0.25x\""));
}

TEST(PerformanceTableRoscoErrors, NanCell) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  const fs::path file = mutated_dtu(dir, 130, [](auto& t) { t[40] = "nan"; });
  const ConfigError e = rosco_error(file);
  EXPECT_EQ(e.where(), "line 130");
  EXPECT_THAT(e.what(), HasSubstr("expected a finite number, got \"nan\""));
}

TEST(PerformanceTableRoscoErrors, InfiniteWindSpeed) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  const fs::path file = mutated_dtu(dir, 9, [](auto& t) { t[0] = "inf"; });
  const ConfigError e = rosco_error(file);
  EXPECT_EQ(e.where(), "line 9");
  EXPECT_THAT(e.what(), HasSubstr("expected a finite number, got \"inf\""));
}

TEST(PerformanceTableRoscoErrors, NegativeTsr) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  const fs::path file = mutated_dtu(dir, 7, [](auto& t) { t[0] = "-3.0"; });
  const ConfigError e = rosco_error(file);
  EXPECT_EQ(e.where(), "line 7");
  EXPECT_THAT(e.what(), HasSubstr("expected TSR values > 0, got -3 (value 1)"));
}

TEST(PerformanceTableRoscoErrors, ZeroTsr) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  const fs::path file = mutated_dtu(dir, 7, [](auto& t) { t[0] = "0"; });
  const ConfigError e = rosco_error(file);
  EXPECT_EQ(e.where(), "line 7");
  EXPECT_THAT(e.what(), HasSubstr("expected TSR values > 0, got 0 (value 1)"));
}

TEST(PerformanceTableRoscoErrors, NonAscendingPitch) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  const fs::path file = mutated_dtu(dir, 5, [](auto& t) { std::swap(t[10], t[11]); });
  const ConfigError e = rosco_error(file);
  EXPECT_EQ(e.where(), "line 5");
  EXPECT_THAT(e.what(), HasSubstr("expected strictly ascending pitch values, got 1.5 deg after "
                                  "1.75 deg (values 11 and 12)"));
}

TEST(PerformanceTableRoscoErrors, NonAscendingTsr) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  const fs::path file = mutated_dtu(dir, 7, [](auto& t) { t[5] = t[4]; });
  const ConfigError e = rosco_error(file);
  EXPECT_EQ(e.where(), "line 7");
  EXPECT_THAT(e.what(), HasSubstr("expected strictly ascending TSR values, got 4 after 4"));
}

TEST(PerformanceTableRoscoErrors, DuplicateBlock) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  std::vector<std::string> lines = read_lines(rosco_file("DTU10MW"));
  lines[114] = "# Power coefficient";
  const fs::path file = dir / "two_power_blocks.txt";
  write_lines(file, lines);
  const ConfigError e = rosco_error(file);
  EXPECT_EQ(e.where(), "line 115");
  EXPECT_THAT(e.what(), HasSubstr("got a second one (the first is at line 11)"));
}

TEST(PerformanceTableRoscoErrors, DataBeforeAnySection) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  std::vector<std::string> lines = read_lines(rosco_file("DTU10MW"));
  lines.insert(lines.begin() + 1, "1.0 2.0");
  const fs::path file = dir / "stray_data.txt";
  write_lines(file, lines);
  const ConfigError e = rosco_error(file);
  EXPECT_EQ(e.where(), "line 2");
  EXPECT_THAT(e.what(), HasSubstr("expected a section header"));
}

// ---- malformed project CSV files --------------------------------------------------------------

// The DTU table as project CSV, lines editable. Data row k (0-based) is on line 6 + k.
std::vector<std::string> dtu_csv_lines(const fs::path& dir) {
  const fs::path csv = dir / "dtu_performance.csv";
  import_rosco_performance(rosco_file("DTU10MW"), csv, "test");
  return read_lines(csv);
}

fs::path write_csv(const fs::path& dir, const std::vector<std::string>& lines) {
  const fs::path file = dir / "edited_performance.csv";
  write_lines(file, lines);
  return file;
}

TEST(PerformanceTableCsvErrors, MissingFile) {
  const test::ScratchDir scratch("perf");
  const fs::path missing = scratch.path() / "nothere_performance.csv";
  const ConfigError e = csv_error(missing);
  EXPECT_EQ(e.where(), "file");
  EXPECT_THAT(e.what(), HasSubstr("does not exist"));
}

TEST(PerformanceTableCsvErrors, WrongFirstLine) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  std::vector<std::string> lines = dtu_csv_lines(dir);
  lines[0] = "# farm-cosim rotor performance table v2";
  const ConfigError e = csv_error(write_csv(dir, lines));
  EXPECT_EQ(e.where(), "line 1");
  EXPECT_THAT(e.what(), HasSubstr("expected the first line '# farm-cosim rotor performance table "
                                  "v1', got '# farm-cosim rotor performance table v2'"));
}

TEST(PerformanceTableCsvErrors, MissingSourceLine) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  std::vector<std::string> lines = dtu_csv_lines(dir);
  lines.erase(lines.begin() + 1);
  const ConfigError e = csv_error(write_csv(dir, lines));
  EXPECT_EQ(e.where(), "line 4");
  EXPECT_THAT(e.what(), HasSubstr("expected a '# source: ...' line"));
}

TEST(PerformanceTableCsvErrors, MissingRow) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  std::vector<std::string> lines = dtu_csv_lines(dir);
  lines.erase(lines.begin() + 1000);
  const ConfigError e = csv_error(write_csv(dir, lines));
  // Rows after the gap are one node early: the first misfit is the pitch of line 1001.
  EXPECT_EQ(e.where(), "line 1001");
  EXPECT_THAT(e.what(), HasSubstr("expected pitch_deg"));
}

TEST(PerformanceTableCsvErrors, TruncatedFile) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  std::vector<std::string> lines = dtu_csv_lines(dir);
  lines.pop_back();
  const ConfigError e = csv_error(write_csv(dir, lines));
  EXPECT_EQ(e.where(), "line 4996");
  EXPECT_THAT(e.what(), HasSubstr("expected 104 x 48 = 4992 data rows (header line 4), got 4991"));
}

TEST(PerformanceTableCsvErrors, DuplicateNode) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  std::vector<std::string> lines = dtu_csv_lines(dir);
  lines[6 + 300] = lines[5 + 300];  // node 301 given twice, node 302 missing
  const ConfigError e = csv_error(write_csv(dir, lines));
  EXPECT_EQ(e.where(), "line 307");
  EXPECT_THAT(e.what(), HasSubstr("expected pitch_deg"));
}

TEST(PerformanceTableCsvErrors, TsrChangesInsideAGroup) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  std::vector<std::string> lines = dtu_csv_lines(dir);
  lines[5 + 104 + 3] = "-0.25,3.3,0.1,0.1,0.1";  // TSR group 2 is 3.25
  const ConfigError e = csv_error(write_csv(dir, lines));
  EXPECT_EQ(e.where(), "line 113");
  EXPECT_THAT(e.what(), HasSubstr("expected tsr 3.25"));
  EXPECT_THAT(e.what(), HasSubstr("got 3.2999999999999998"));
}

TEST(PerformanceTableCsvErrors, NonNumericCell) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  std::vector<std::string> lines = dtu_csv_lines(dir);
  lines[5 + 10] = "1.5,3,abc,0.2,0.03";
  const ConfigError e = csv_error(write_csv(dir, lines));
  EXPECT_EQ(e.where(), "line 16");
  EXPECT_THAT(e.what(), HasSubstr("expected a number, got \"abc\""));
}

TEST(PerformanceTableCsvErrors, NanCell) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  std::vector<std::string> lines = dtu_csv_lines(dir);
  lines[5 + 10] = "1.5,3,0.1,nan,0.03";
  const ConfigError e = csv_error(write_csv(dir, lines));
  EXPECT_EQ(e.where(), "line 16");
  EXPECT_THAT(e.what(), HasSubstr("expected a finite number, got \"nan\""));
}

TEST(PerformanceTableCsvErrors, WrongFieldCount) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  std::vector<std::string> lines = dtu_csv_lines(dir);
  lines[5 + 10] = "1.5,3,0.1,0.2";
  const ConfigError e = csv_error(write_csv(dir, lines));
  EXPECT_EQ(e.where(), "line 16");
  EXPECT_THAT(e.what(), HasSubstr("expected 5 comma-separated values"));
  EXPECT_THAT(e.what(), HasSubstr("got 4"));
}

TEST(PerformanceTableCsvErrors, NegativeTsr) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  std::vector<std::string> lines = dtu_csv_lines(dir);
  lines[5] = "-1,-3,0.090725,0.19366700000000001,0.030270999999999999";
  const ConfigError e = csv_error(write_csv(dir, lines));
  EXPECT_EQ(e.where(), "line 6");
  EXPECT_THAT(e.what(), HasSubstr("expected tsr > 0, got -3"));
}

TEST(PerformanceTableCsvErrors, NodeCountLargerThanTheFile) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  std::vector<std::string> lines = dtu_csv_lines(dir);
  lines[3] = "# pitch: 104 values, deg; tsr: 999999999 values";
  const ConfigError e = csv_error(write_csv(dir, lines));
  EXPECT_EQ(e.where(), "line 4");
  EXPECT_THAT(e.what(), HasSubstr("expected at most 4997 nodes"));
}

TEST(PerformanceTableCsvErrors, WrongColumnHeader) {
  const test::ScratchDir scratch("perf");
  const fs::path& dir = scratch.path();
  std::vector<std::string> lines = dtu_csv_lines(dir);
  lines[4] = "pitch_rad,tsr,cp,ct,cq";
  const ConfigError e = csv_error(write_csv(dir, lines));
  EXPECT_EQ(e.where(), "line 5");
  EXPECT_THAT(e.what(), HasSubstr("expected the column header 'pitch_deg,tsr,cp,ct,cq'"));
}

TEST(PerformanceTableCheck, RejectsInconsistentTables) {
  PerformanceTable t;
  t.pitch_rad = {0.0, 0.1};
  t.tsr = {2.0, 3.0, 4.0};
  t.cp = Eigen::MatrixXd::Zero(3, 2);
  t.ct = Eigen::MatrixXd::Zero(3, 2);
  t.cq = Eigen::MatrixXd::Zero(3, 2);
  EXPECT_NO_THROW(check_performance_table(t));
  PerformanceTable bad = t;
  bad.ct = Eigen::MatrixXd::Zero(2, 3);  // transposed
  EXPECT_THROW(check_performance_table(bad), std::invalid_argument);
  bad = t;
  bad.tsr = {2.0, 2.0, 4.0};
  EXPECT_THROW(check_performance_table(bad), std::invalid_argument);
  bad = t;
  bad.cq(1, 1) = std::nan("");
  EXPECT_THROW(check_performance_table(bad), std::invalid_argument);
  bad = t;
  bad.pitch_rad = {0.0};
  bad.cp = bad.ct = bad.cq = Eigen::MatrixXd::Zero(3, 1);
  EXPECT_THROW(check_performance_table(bad), std::invalid_argument);
}

}  // namespace
}  // namespace farm::core
