// Signals: values at and between knots, holding outside, YAML and CSV errors that name the
// file and the place, the shipped AGC test signal.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "core/config/yaml_reader.h"
#include "core/signals/signal.h"

namespace farm::core {
namespace {

namespace fs = std::filesystem;

const fs::path kSourceDir = FARM_SOURCE_DIR;
const fs::path kShippedAgc = kSourceDir / "configs" / "signals" / "agc_test_signal_40min.csv";

// Every test gets a fresh folder, so tests can run in parallel processes.
class SignalFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("farm_signal_" + std::to_string(::getpid()) + "_" +
                                        info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    set_data_root(kSourceDir);
  }
  void TearDown() override {
    fs::remove_all(dir_);
    set_data_root(kSourceDir);
  }

  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

  // Parses `wind` from a YAML document and checks that nothing else was left unread.
  SignalPtr parse(const std::string& yaml, const std::string& key = "wind") {
    yaml_file_ = write("scenario.yaml", yaml);
    const YamlMap top(load_yaml_file(yaml_file_), yaml_file_);
    SignalPtr s = parse_signal(top, key);
    top.finish();
    return s;
  }

  // The ConfigError a YAML document raises (fails the test if it raises none).
  ConfigError parse_error(const std::string& yaml, const std::string& key = "wind") {
    try {
      parse(yaml, key);
    } catch (const ConfigError& e) {
      return e;
    }
    ADD_FAILURE() << "no ConfigError for:\n" << yaml;
    return ConfigError("", "", "");
  }

  ConfigError csv_error(const std::string& csv) {
    const fs::path p = write("series.csv", csv);
    try {
      read_csv_series(p, "time_s", "r");
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), p.string());
      return e;
    }
    ADD_FAILURE() << "no ConfigError for:\n" << csv;
    return ConfigError("", "", "");
  }

  fs::path dir_;
  fs::path yaml_file_;
};

TEST(SignalTest, ConstantIsTheSameAtEveryTime) {
  const SignalPtr s = make_constant(11.4);
  EXPECT_EQ(s->at(-1e9), 11.4);
  EXPECT_EQ(s->at(0.0), 11.4);
  EXPECT_EQ(s->at(1e9), 11.4);
}

TEST(SignalTest, StepsJumpAtEachTimeAndHoldUntilTheNext) {
  const SignalPtr s = make_steps(8.0, {100.0, 200.0}, {10.0, 12.0});
  EXPECT_EQ(s->at(-5.0), 8.0);
  EXPECT_EQ(s->at(99.999), 8.0);
  EXPECT_EQ(s->at(100.0), 10.0);  // the new value holds from its own time on
  EXPECT_EQ(s->at(150.0), 10.0);
  EXPECT_EQ(s->at(199.999), 10.0);
  EXPECT_EQ(s->at(200.0), 12.0);
  EXPECT_EQ(s->at(1e6), 12.0);
  EXPECT_EQ(make_steps(3.0, {}, {})->at(50.0), 3.0);
}

TEST(SignalTest, RampsInterpolateLinearlyAndHoldOutside) {
  const SignalPtr s = make_ramps({10.0, 20.0, 40.0}, {8.0, 12.0, 2.0});
  EXPECT_EQ(s->at(-100.0), 8.0);
  EXPECT_EQ(s->at(10.0), 8.0);
  EXPECT_DOUBLE_EQ(s->at(12.5), 9.0);
  EXPECT_EQ(s->at(20.0), 12.0);
  EXPECT_DOUBLE_EQ(s->at(30.0), 7.0);
  EXPECT_DOUBLE_EQ(s->at(39.0), 2.5);
  EXPECT_EQ(s->at(40.0), 2.0);
  EXPECT_EQ(s->at(1e6), 2.0);
}

TEST(SignalTest, TimeSeriesPreviousHoldsTheLastSample) {
  const SignalPtr s = make_time_series({0.0, 2.0, 4.0}, {1.0, 5.0, -3.0}, Interpolation::kPrevious);
  EXPECT_EQ(s->at(-1.0), 1.0);
  EXPECT_EQ(s->at(0.0), 1.0);
  EXPECT_EQ(s->at(1.999), 1.0);
  EXPECT_EQ(s->at(2.0), 5.0);
  EXPECT_EQ(s->at(3.5), 5.0);
  EXPECT_EQ(s->at(4.0), -3.0);
  EXPECT_EQ(s->at(99.0), -3.0);
  const SignalPtr lin = make_time_series({0.0, 2.0, 4.0}, {1.0, 5.0, -3.0}, Interpolation::kLinear);
  EXPECT_DOUBLE_EQ(lin->at(1.0), 3.0);
  EXPECT_DOUBLE_EQ(lin->at(3.0), 1.0);
  EXPECT_EQ(lin->at(-1.0), 1.0);
  EXPECT_EQ(lin->at(5.0), -3.0);
}

TEST(SignalTest, ScaledAddsBaseTimesAmplitudeAndShiftsTime) {
  const SignalPtr r = make_ramps({0.0, 10.0}, {0.0, 1.0});
  const SignalPtr s = make_scaled(r, 3.5e6, 0.5e6, 4.0);
  EXPECT_DOUBLE_EQ(s->at(0.0), 3.5e6 + 0.5e6 * 0.4);  // reads r at t + 4
  EXPECT_DOUBLE_EQ(s->at(6.0), 4.0e6);
  EXPECT_DOUBLE_EQ(s->at(-10.0), 3.5e6);
}

TEST(SignalTest, MakeFunctionsRejectInvalidSeries) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(make_ramps({0.0, 1.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(make_ramps({}, {}), std::invalid_argument);
  EXPECT_THROW(make_ramps({0.0, 0.0}, {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(make_steps(0.0, {2.0, 1.0}, {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(make_time_series({0.0, 1.0}, {1.0, nan}, Interpolation::kLinear),
               std::invalid_argument);
  EXPECT_THROW(make_constant(nan), std::invalid_argument);
  EXPECT_THROW(make_scaled(nullptr, 0.0, 1.0, 0.0), std::invalid_argument);
}

TEST_F(SignalFiles, YamlBareNumberAndConstant) {
  EXPECT_EQ(parse("wind: 11.4\n")->at(123.0), 11.4);
  EXPECT_EQ(parse("wind: {type: constant, value: 9}\n")->at(0.0), 9.0);
}

TEST_F(SignalFiles, YamlStepsAndRamps) {
  const SignalPtr steps =
      parse("wind: {type: steps, initial: 8, times_s: [100, 200], values: [10, 12]}\n");
  EXPECT_EQ(steps->at(99.0), 8.0);
  EXPECT_EQ(steps->at(100.0), 10.0);
  EXPECT_EQ(steps->at(250.0), 12.0);
  const SignalPtr ramps = parse("wind:\n  type: ramps\n  times_s: [0, 100]\n  values: [8, 12]\n");
  EXPECT_DOUBLE_EQ(ramps->at(25.0), 9.0);
  EXPECT_EQ(ramps->at(200.0), 12.0);
}

TEST_F(SignalFiles, YamlCsvResolvesFileNextToTheYamlAndScales) {
  write("winds/met.csv", "# measured\ntime_s,u_m_s,other\n0,8,1\n10,10,1\n20,6,1\n");
  const SignalPtr lin = parse("wind: {type: csv, file: winds/met.csv, column: u_m_s}\n");
  EXPECT_EQ(lin->at(10.0), 10.0);
  EXPECT_DOUBLE_EQ(lin->at(15.0), 8.0);
  EXPECT_EQ(lin->at(-1.0), 8.0);
  EXPECT_EQ(lin->at(30.0), 6.0);
  const SignalPtr held = parse(
      "wind: {type: csv, file: winds/met.csv, column: u_m_s, interpolation: previous,"
      " scale: 2, offset: 1}\n");
  EXPECT_EQ(held->at(15.0), 21.0);
  EXPECT_EQ(held->at(20.0), 13.0);
  write("winds/t.csv", "t,u\n0,1\n1,3\n");
  EXPECT_DOUBLE_EQ(
      parse("wind: {type: csv, file: winds/t.csv, time_column: t, column: u}\n")->at(0.5), 2.0);
}

TEST_F(SignalFiles, YamlAgcUsesTheShippedFileByDefault) {
  const SignalPtr p = parse("p_ref: {type: agc, base: 3.5e6, amplitude: 0.5e6}\n", "p_ref");
  EXPECT_EQ(p->at(0.0), 3.5e6);
  EXPECT_EQ(p->at(2.0), 3.5e6 + 0.5e6 * 0.056168505516549651);
  const SignalPtr shifted =
      parse("p_ref: {type: agc, base: 0, amplitude: 1, time_shift_s: 2}\n", "p_ref");
  EXPECT_EQ(shifted->at(0.0), 0.056168505516549651);
  // Between samples the seed authors' interp1 interpolates linearly.
  EXPECT_DOUBLE_EQ(shifted->at(-1.0), 0.5 * 0.056168505516549651);
}

TEST_F(SignalFiles, YamlAgcRelativeFileOverridesTheDefault) {
  write("sig/agc.csv", "time_s,r\n0,0.5\n10,-0.5\n");
  const SignalPtr p = parse("p: {type: agc, base: 1, amplitude: 2, file: sig/agc.csv}\n", "p");
  EXPECT_EQ(p->at(0.0), 2.0);
  EXPECT_DOUBLE_EQ(p->at(5.0), 1.0);
}

TEST_F(SignalFiles, YamlAgcWithoutDataRootAsksForFile) {
  set_data_root({});
  EXPECT_TRUE(default_agc_signal_path().empty());
  const ConfigError e = parse_error("p: {type: agc, base: 1, amplitude: 2}\n", "p");
  EXPECT_EQ(e.file(), yaml_file_.string());
  EXPECT_EQ(e.where(), "p");
  EXPECT_NE(std::string(e.what()).find("file:"), std::string::npos) << e.what();
  set_data_root(dir_);  // a data root without the file
  const ConfigError missing = parse_error("p: {type: agc, base: 1, amplitude: 2}\n", "p");
  EXPECT_NE(std::string(missing.what()).find("agc_test_signal_40min.csv"), std::string::npos);
}

TEST_F(SignalFiles, YamlErrorsNameFileAndKeyPath) {
  struct Case {
    std::string yaml, where, says;
  };
  const std::vector<Case> cases = {
      {"wind: {type: ramps, times_s: [0, 10, 5], values: [1, 2, 3]}\n", "wind.times_s[2]",
       "increasing"},
      {"wind: {type: steps, initial: 1, times_s: [0, 0], values: [1, 2]}\n", "wind.times_s[1]",
       "increasing"},
      {"wind: {type: ramps, times_s: [0, 10], values: [1]}\n", "wind.values", "2 values"},
      {"wind: {type: ramps, times_s: [0, 10], values: [1, .nan]}\n", "wind.values[1]", "finite"},
      {"wind: {type: ramps, times_s: [0, .inf], values: [1, 2]}\n", "wind.times_s[1]", "finite"},
      {"wind: {type: gusts, value: 1}\n", "wind.type", "constant"},
      {"wind: {value: 1}\n", "wind.type", "missing"},
      {"wind: {type: constant, value: 1, extra: 2}\n", "wind.extra", "unknown key"},
      {"wind: {type: steps, times_s: [1], values: [2]}\n", "wind.initial", "missing"},
      {"wind: fast\n", "wind", "a number"},
      {"wind: .nan\n", "wind", "finite"},
      {"wind: [1, 2]\n", "wind", "a number"},
      {"other: 1\n", "wind", "missing"},
      {"wind: {type: csv, file: nowhere.csv, column: u}\n", "wind.file", "does not exist"},
      {"wind: {type: csv, file: x.csv, column: u, interpolation: cubic}\n", "wind.interpolation",
       "previous"},
      {"wind: {type: agc, base: 1}\n", "wind.amplitude", "missing"},
      {"wind: {type: agc, base: 1, amplitude: 1, file: none.csv}\n", "wind.file", "does not exist"},
      {"wind: {type: agc, base: 1, amplitude: 1, time_shift: 114}\n", "wind.time_shift",
       "unknown key"},
      // Names longer than NAME_MAX: not there, rather than a filesystem_error.
      {"wind: {type: csv, file: " + std::string(300, 'c') + ".csv, column: u}\n", "wind.file",
       "does not exist"},
      {"wind: {type: agc, base: 1, amplitude: 1, file: " + std::string(300, 'a') + "}\n",
       "wind.file", "does not exist"},
  };
  write("x.csv", "time_s,u\n0,1\n");
  for (const Case& c : cases) {
    const ConfigError e = parse_error(c.yaml);
    EXPECT_EQ(e.file(), yaml_file_.string()) << c.yaml;
    EXPECT_EQ(e.where(), c.where) << c.yaml << e.what();
    EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << c.yaml << e.what();
  }
}

TEST_F(SignalFiles, YamlErrorsInsideNestedMapsCarryTheFullPath) {
  yaml_file_ = write("farm.yaml",
                     "turbines:\n  - wind: {type: steps, initial: 8, times_s: [5, 4],"
                     " values: [1, 2]}\n");
  const YamlMap top(load_yaml_file(yaml_file_), yaml_file_);
  const std::vector<YamlMap> turbines = top.list_of_maps("turbines");
  try {
    parse_signal(turbines.at(0), "wind");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), yaml_file_.string());
    EXPECT_EQ(e.where(), "turbines[0].wind.times_s[1]");
  }
}

TEST_F(SignalFiles, YamlCsvContentErrorsNameTheCsvLine) {
  write("bad.csv", "time_s,u\n0,1\n1,oops\n");
  const ConfigError e = parse_error("wind: {type: csv, file: bad.csv, column: u}\n");
  EXPECT_EQ(e.file(), (dir_ / "bad.csv").string());
  EXPECT_EQ(e.where(), "line 3, column 'u'");
}

TEST_F(SignalFiles, CsvSkipsCommentsBlankLinesAndCarriageReturns) {
  const fs::path p = write("ok.csv", "# a\n\n  # b\ntime_s , r\r\n0,1\r\n\n2, 3.5 \r\n");
  const CsvSeries s = read_csv_series(p, "time_s", "r");
  EXPECT_EQ(s.times_s, (std::vector<double>{0.0, 2.0}));
  EXPECT_EQ(s.values, (std::vector<double>{1.0, 3.5}));
}

TEST_F(SignalFiles, CsvErrorsNameLineAndColumn) {
  struct Case {
    std::string csv, where, says;
  };
  const std::vector<Case> cases = {
      {"# c\ntime_s,u\n0,1\n", "line 2 (header)", "no column 'r'"},
      {"time,r\n0,1\n", "line 1 (header)", "no column 'time_s'"},
      {"time_s,r,r\n0,1,2\n", "line 1 (header)", "twice"},
      {"time_s,r\n0,1\n2,abc\n", "line 3, column 'r'", "finite number"},
      {"time_s,r\n0,1\n2,\n", "line 3, column 'r'", "finite number"},
      {"time_s,r\n0,1\n2,nan\n", "line 3, column 'r'", "finite number"},
      {"time_s,r\n0,1\n2,1e999\n", "line 3, column 'r'", "finite number"},
      {"time_s,r\n0,1\n2,3 4\n", "line 3, column 'r'", "finite number"},
      {"time_s,r\n0,1\n# gap\n0,2\n", "line 4, column 'time_s'", "increase"},
      {"time_s,r\n5,1\n4,2\n", "line 3, column 'time_s'", "increase"},
      {"time_s,r\n0,1,2\n", "line 2", "2 comma-separated fields"},
      {"time_s,r\n", "line 1 (header)", "no data rows"},
      {"# only a comment\n", "header", "no header"},
  };
  for (const Case& c : cases) {
    const ConfigError e = csv_error(c.csv);
    EXPECT_EQ(e.where(), c.where) << c.csv << e.what();
    EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << c.csv << e.what();
  }
  try {
    read_csv_series(dir_ / "absent.csv", "time_s", "r");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), (dir_ / "absent.csv").string());
  }
}

TEST_F(SignalFiles, WriteCsvSeriesRoundTripsBitForBit) {
  const CsvSeries in{{1e-300, 0.1, 1.0 / 3.0, 1.0, 7e22},
                     {-0.0, 0.056168505516549651, 2.0 / 3.0, -1.7976931348623157e308, 5e-324}};
  const fs::path p = dir_ / "out.csv";
  write_csv_series(p, {"source: test", "second line"}, "time_s", "r", in);
  const CsvSeries back = read_csv_series(p, "time_s", "r");
  ASSERT_EQ(back.times_s.size(), in.times_s.size());
  for (std::size_t i = 0; i < in.times_s.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back.times_s[i]),
              std::bit_cast<std::uint64_t>(in.times_s[i]));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back.values[i]),
              std::bit_cast<std::uint64_t>(in.values[i]));
  }
  std::ifstream f(p);
  std::string l1, l2, l3, l4;
  std::getline(f, l1);
  std::getline(f, l2);
  std::getline(f, l3);
  std::getline(f, l4);
  EXPECT_EQ(l1, "# source: test");
  EXPECT_EQ(l2, "# second line");
  EXPECT_EQ(l3, "time_s,r");
  EXPECT_EQ(l4, "1e-300,-0");
  EXPECT_THROW(write_csv_series(p, {"two\nlines"}, "time_s", "r", in), std::invalid_argument);
  EXPECT_THROW(write_csv_series(p, {}, "time,s", "r", in), std::invalid_argument);
  EXPECT_THROW(write_csv_series(p, {}, "time_s", "r", CsvSeries{{1.0, 0.0}, {1.0, 2.0}}),
               std::invalid_argument);
  EXPECT_THROW(write_csv_series(dir_ / "no" / "such" / "dir.csv", {}, "time_s", "r", in),
               std::runtime_error);
}

TEST(SignalAgcFile, DefaultFileIsTheFortyMinuteTestSignal) {
  set_data_root(FARM_SOURCE_DIR);
  ASSERT_EQ(default_agc_signal_path(), kShippedAgc.lexically_normal());
  const CsvSeries s = read_csv_series(default_agc_signal_path(), "time_s", "r");
  ASSERT_EQ(s.times_s.size(), 1201u);
  for (std::size_t i = 0; i < s.times_s.size(); ++i) {
    ASSERT_EQ(s.times_s[i], 2.0 * static_cast<double>(i));
  }
  const auto [lo, hi] = std::minmax_element(s.values.begin(), s.values.end());
  EXPECT_GE(*lo, -0.93);
  EXPECT_LT(*lo, -0.9);
  EXPECT_EQ(*hi, 1.0);
  EXPECT_EQ(s.values[1], 0.056168505516549651);
  const SignalPtr r = make_time_series(s.times_s, s.values, Interpolation::kLinear);
  EXPECT_EQ(r->at(2.0), 0.056168505516549651);
  EXPECT_EQ(r->at(1e5), s.values.back());

  // The header records where the data came from.
  std::ifstream f(kShippedAgc);
  std::string first, second;
  std::getline(f, first);
  std::getline(f, second);
  EXPECT_EQ(first.rfind("# source: github.com/JeanGonzalezSilva/DR-basic", 0), 0u) << first;
  EXPECT_EQ(second,
            "# converted from tests/data/signals/agc_test_signal_40min.csv by "
            "farm::core::write_csv_series");
}

TEST(SignalAgcFile, ShippedFileEqualsTheOriginalBitForBit) {
  const fs::path original = kSourceDir / "tests" / "data" / "signals" / "agc_test_signal_40min.csv";
  ASSERT_TRUE(fs::exists(original)) << original;
  const CsvSeries a = read_csv_series(original, "time_s", "r");
  const CsvSeries b = read_csv_series(kShippedAgc, "time_s", "r");
  ASSERT_EQ(a.times_s.size(), b.times_s.size());
  for (std::size_t i = 0; i < a.times_s.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.times_s[i]),
              std::bit_cast<std::uint64_t>(b.times_s[i]));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.values[i]), std::bit_cast<std::uint64_t>(b.values[i]));
  }
  std::ifstream fa(original), fb(kShippedAgc);
  std::string la, lb;
  std::getline(fa, la);
  std::getline(fb, lb);
  EXPECT_EQ(la, lb);  // the source line is kept verbatim
}

}  // namespace
}  // namespace farm::core
