// Runs whose series go to disk: the CSV files in the output folder grow while the run goes on
// (read between steps through the progress callback), no row stays in memory, and the files,
// hashes and summaries are those of the same run with its columns kept in memory.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "farmsim/lib/farm_simulation.h"
#include "farmsim/lib/simulation.h"
#include "paths.h"
#include "scratch_dir.h"

namespace farm {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t lines_of(const fs::path& p) {
  const std::string text = read(p);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// A shipped scenario copied into `dir` with its duration set to `duration`.
fs::path with_duration(const std::string& scenario, const fs::path& dir,
                       const std::string& duration) {
  const fs::path p = test::scenario_copy(scenario, dir, "scenario.yaml");
  test::write_file(p, std::regex_replace(test::read_file(p), std::regex("duration_s: .*"),
                                         "duration_s: " + duration));
  return p;
}

}  // namespace

TEST(StreamedResults, FarmCsvFilesGrowDuringTheRunAndMatchTheInMemoryRun) {
  test::ScratchDir dir("streamed");
  const auto s = sim::load_farm_scenario(with_duration("farm_row3_quick.yaml", dir.path(), "60"));
  const fs::path out = dir.path() / "out";
  fs::create_directories(out);
  const fs::path t1 = out / sim::turbine_csv_name(s.farm.turbines[0].id);
  std::size_t bytes_at_half = 0, last_bytes = 0, growths = 0;
  const auto streamed =
      sim::run_farm_scenario(s, sim::SeriesOutput::to_folder(out), [&](long k, long n) {
        const std::size_t bytes = fs::file_size(t1);
        if (bytes > last_bytes) ++growths;
        last_bytes = bytes;
        if (k == n / 2) bytes_at_half = bytes;
      });
  ASSERT_EQ(streamed.turbines.size(), 3u);
  // 600 rows of 27 channels are about 240 kB a turbine: most of the first half is on disk by
  // half-way (a 64 KiB buffer at most is not),
  // and the file grew many times as the run went, not once at its end.
  EXPECT_GT(bytes_at_half, 40000u);
  EXPECT_GT(growths, 3u);
  EXPECT_EQ(streamed.farm.rows_in_memory(), 0u);
  for (const auto& t : streamed.turbines) EXPECT_EQ(t.rows_in_memory(), 0u);

  const auto memory = sim::run_farm_scenario(s, sim::SeriesOutput::in_memory());
  EXPECT_EQ(streamed.hash(), memory.hash());
  EXPECT_EQ(streamed.summary.dump(), memory.summary.dump());
  const fs::path reference = dir.path() / "reference";
  fs::create_directories(reference);
  memory.farm.write_csv(reference / sim::kFarmCsvName);
  EXPECT_EQ(read(out / sim::kFarmCsvName), read(reference / sim::kFarmCsvName));
  for (std::size_t i = 0; i < memory.turbines.size(); ++i) {
    const std::string name = sim::turbine_csv_name(s.farm.turbines[i].id);
    memory.turbines[i].write_csv(reference / name);
    EXPECT_EQ(read(out / name), read(reference / name)) << name;
    EXPECT_EQ(lines_of(out / name), memory.turbines[i].rows() + 1) << name;
  }
}

TEST(StreamedResults, SingleTurbineCsvGrowsDuringTheRunAndMatchesTheInMemoryRun) {
  test::ScratchDir dir("streamed");
  const auto s = sim::load_scenario(with_duration("dtu10mw_quick.yaml", dir.path(), "60"));
  const fs::path out = dir.path() / "out";
  fs::create_directories(out);
  std::size_t bytes_at_half = 0;
  const auto streamed =
      sim::run_scenario(s, sim::SeriesOutput::to_folder(out), [&](long k, long n) {
        if (k == n / 2) bytes_at_half = fs::file_size(out / sim::kSingleTurbineCsvName);
      });
  EXPECT_GT(bytes_at_half, 20000u);
  EXPECT_EQ(streamed.series.rows_in_memory(), 0u);
  const auto memory = sim::run_scenario(s, sim::SeriesOutput::in_memory());
  EXPECT_EQ(streamed.series.hash(), memory.series.hash());
  EXPECT_EQ(streamed.summary.dump(), memory.summary.dump());
  memory.series.write_csv(dir.path() / "reference.csv");
  EXPECT_EQ(read(out / sim::kSingleTurbineCsvName), read(dir.path() / "reference.csv"));
}

}  // namespace farm
