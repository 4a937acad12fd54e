// `farmsim run` writes the series as the run records them: every turbine's CSV grows in the
// results' staging folder (.OUT.staging-XXXXXX beside --out) while the process runs. Written at
// the end, one after the other, the last turbine's file would only start once the first one was
// complete; here both are seen part-written at once.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <regex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "paths.h"
#include "scratch_dir.h"

namespace fs = std::filesystem;
using namespace farm;

namespace {

// The staging folder of `out` (none: empty path).
fs::path staging_of(const fs::path& out) {
  std::string prefix = ".";
  prefix += out.filename().string();
  prefix += ".staging-";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out.parent_path(), ec)) {
    const std::string name = e.path().filename().string();
    if (name.compare(0, prefix.size(), prefix) == 0) return e.path();
  }
  return {};
}

}  // namespace

TEST(StreamedRun, FarmCsvGrowsInTheStagingFolderWhileTheRunGoesOn) {
  test::ScratchDir dir("streamed_run");
  const fs::path scenario = test::scenario_copy("farm_row3_quick.yaml", dir.path(), "long.yaml");
  // 25 times the shipped duration: 30000 rows a turbine, about 12 MB of CSV.
  test::write_file(scenario, std::regex_replace(test::read_file(scenario),
                                                std::regex("duration_s: .*"), "duration_s: 3000"));
  const fs::path out = dir.path() / "results";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string exe = FARMSIM_EXE, s = scenario.string(), o = out.string();
    ::execl(exe.c_str(), exe.c_str(), "run", s.c_str(), "--transport", "inproc", "--quiet",
            "--no-plots", "--out", o.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Poll until the child exits (at most 10 minutes): the sizes of the first and the last
  // turbine's staged CSV, seen together.
  std::vector<std::pair<std::uintmax_t, std::uintmax_t>> seen;
  int status = 0;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(10);
  while (::waitpid(child, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > give_up) {
      ::kill(child, SIGKILL);
      ::waitpid(child, &status, 0);
      FAIL() << "farmsim run did not end within 10 minutes";
    }
    const fs::path staging = staging_of(out);
    if (!staging.empty()) {
      std::error_code ec1, ec3;
      const auto first = fs::file_size(staging / "turbine_01.csv", ec1);
      const auto last = fs::file_size(staging / "turbine_03.csv", ec3);
      if (!ec1 && !ec3) seen.emplace_back(first, last);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
  const std::uintmax_t first_final = fs::file_size(out / "turbine_01.csv");
  const std::size_t both_growing =
      static_cast<std::size_t>(std::count_if(seen.begin(), seen.end(), [&](const auto& s) {
        return s.first < first_final && s.second > 10000;  // the last one has rows already
      }));
  EXPECT_GE(both_growing, 1u) << seen.size() << " polls saw the staging folder";
  const std::string text = test::read_file(out / "turbine_01.csv");
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 30000 + 2);  // header + rows 0..30000
  EXPECT_TRUE(staging_of(out).empty()) << "the staging folder was left behind";
}
