// TimeSeries as a sink: rows streamed to a CSV file are on disk while the series grows and none is
// held in memory; the file is the text write_csv gives for the same rows kept in memory, the hash
// is the same, and the streaming statistics are the column pass's (std within rounding).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "recorder/results/summary.h"
#include "recorder/results/time_series.h"
#include "scratch_dir.h"

using namespace farm;
namespace fs = std::filesystem;

namespace {
std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::vector<double>> random_rows(std::size_t n, std::size_t channels) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 1e3);
  std::vector<std::vector<double>> rows(n, std::vector<double>(channels));
  for (std::size_t r = 0; r < n; ++r) {
    rows[r][0] = 0.05 * static_cast<double>(r);
    for (std::size_t c = 1; c < channels; ++c) rows[r][c] = noise(rng) / static_cast<double>(c);
  }
  return rows;
}
}  // namespace

TEST(TimeSeriesSink, StreamedRowsAreOnDiskDuringTheRunAndNotInMemory) {
  test::ScratchDir dir("series");
  const std::vector<std::string> names = {"Time_s", "A_kW", "B_m_s", "C_deg"};
  const auto rows = random_rows(20000, names.size());
  sim::TimeSeries disk(names, {dir.path() / "s.csv", false});
  std::uintmax_t size_before_end = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    disk.append(rows[r]);
    EXPECT_EQ(disk.rows_in_memory(), 0u);
    if (r == rows.size() / 2) size_before_end = fs::file_size(dir.path() / "s.csv");
  }
  EXPECT_EQ(disk.rows(), rows.size());
  // Half the rows are about 0.5 MB of text: most of it is in the file before the series ends.
  EXPECT_GT(size_before_end, 200000u);
  disk.close_csv();
  EXPECT_THROW(disk.column("A_kW"), std::logic_error);

  sim::TimeSeries memory(names);
  for (const auto& r : rows) memory.append(r);
  EXPECT_EQ(memory.rows_in_memory(), rows.size());
  memory.write_csv(dir.path() / "m.csv");
  EXPECT_EQ(read(dir.path() / "s.csv"), read(dir.path() / "m.csv"));
  EXPECT_EQ(disk.hash(), memory.hash());
  const std::string text = read(dir.path() / "s.csv");
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), static_cast<long>(rows.size() + 1));
}

TEST(TimeSeriesSink, HashIsTheValuesRowByRow) {
  sim::TimeSeries a({"Time_s", "X"}), b({"Time_s", "X"});
  a.append({0.0, 1.0});
  a.append({1.0, 2.0});
  b.append({0.0, 1.0});
  b.append({1.0, std::nextafter(2.0, 3.0)});  // one bit apart
  EXPECT_NE(a.hash(), b.hash());
  sim::TimeSeries c({"Time_s", "X"});
  c.append({0.0, 1.0});
  EXPECT_NE(a.hash(), c.hash());
}

TEST(TimeSeriesSink, StreamingStatisticsAreTheColumnPass) {
  const std::vector<std::string> names = {"Time_s", "A_kW", "B_m_s"};
  const auto rows = random_rows(5000, names.size());
  sim::TimeSeries ts(names, {{}, true});
  for (const auto& r : rows) ts.append(r);
  const auto ch = sim::channel_statistics(ts);
  EXPECT_FALSE(ch.contains("Time_s"));
  for (std::size_t c = 1; c < names.size(); ++c) {
    const auto& v = ts.columns()[c];
    double sum = 0, lo = v[0], hi = v[0];
    for (double x : v) sum += x, lo = std::min(lo, x), hi = std::max(hi, x);
    const double mean = sum / static_cast<double>(v.size());
    double var = 0;
    for (double x : v) var += (x - mean) * (x - mean);
    const double sd = std::sqrt(var / static_cast<double>(v.size() - 1));
    const auto& s = ch[names[c]];
    EXPECT_EQ(s["min"].get<double>(), lo);
    EXPECT_EQ(s["max"].get<double>(), hi);
    EXPECT_EQ(s["mean"].get<double>(), mean);
    EXPECT_NEAR(s["std"].get<double>(), sd, 1e-12 * sd);
    EXPECT_GT(sd, 1.0);
  }
}

TEST(TimeSeriesSink, ARowOfTheWrongSizeAndAnUnwritableFileAreErrors) {
  test::ScratchDir dir("series");
  sim::TimeSeries ts({"Time_s", "X"});
  EXPECT_THROW(ts.append({1.0}), std::logic_error);
  EXPECT_THROW(sim::TimeSeries({"Time_s"}, {dir.path() / "no_such_folder" / "x.csv", false}),
               std::runtime_error);
}
