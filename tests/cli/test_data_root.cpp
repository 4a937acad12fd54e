// FARM_DATA_ROOT relocates the data an executable finds by itself (the default AGC signal,
// <root>/configs/signals/agc_test_signal_40min.csv): with the variable set, `farmsim run` reads
// the copy of configs/ under it, not the source tree compiled in; set to a folder without the
// file, the run stops with exit 2 naming the scenario, the key, the path and the variable.
// The copy's signal is r(t) = 1, so its power reference is 3.5 MW + 0.5 MW = 4000 kW throughout;
// the shipped signal starts at r(0) = 0 (3500 kW).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "farmsim_process.h"
#include "paths.h"
#include "scratch_dir.h"

namespace fs = std::filesystem;
using namespace farm;

namespace {

constexpr const char* kVariable = "FARM_DATA_ROOT";

// Sets (or, with nullopt, unsets) FARM_DATA_ROOT for the children this test starts; restores
// the value it found.
class DataRootVariable {
 public:
  explicit DataRootVariable(const std::optional<fs::path>& value) {
    if (const char* old = std::getenv(kVariable)) old_ = old;
    if (value)
      ::setenv(kVariable, value->c_str(), 1);
    else
      ::unsetenv(kVariable);
  }
  ~DataRootVariable() {
    if (old_)
      ::setenv(kVariable, old_->c_str(), 1);
    else
      ::unsetenv(kVariable);
  }
  DataRootVariable(const DataRootVariable&) = delete;
  DataRootVariable& operator=(const DataRootVariable&) = delete;

 private:
  std::optional<std::string> old_;
};

// The PwrRef_kW column of a single-turbine run's timeseries.csv.
std::vector<double> power_reference_kw(const fs::path& results) {
  std::istringstream in(test::read_file(results / "timeseries.csv"));
  std::string line;
  std::size_t column = std::string::npos;
  std::vector<double> values;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (column == std::string::npos) {
      for (std::size_t i = 0; i < cells.size(); ++i)
        if (cells[i] == "PwrRef_kW") column = i;
      if (column == std::string::npos) return {};
      continue;
    }
    values.push_back(std::stod(cells.at(column)));
  }
  return values;
}

class DataRoot : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = dir_.path() / "install";
    fs::create_directories(root_);
    fs::copy(test::source_dir() / "configs", root_ / "configs", fs::copy_options::recursive);
    test::write_file(root_ / "configs/signals/agc_test_signal_40min.csv",
                     "time_s,r\n0,1\n2400,1\n");
    // The paper's case (type agc without `file:`), 2 s long; its relative turbine and
    // controller paths resolve inside the copy.
    std::string scenario = test::read_file(test::config("scenarios/paper_uniform_9ms.yaml"));
    const std::string shortened =
        std::regex_replace(scenario, std::regex("\nduration_s: [0-9.e]+"), "\nduration_s: 2");
    ASSERT_NE(shortened, scenario) << "no duration_s in paper_uniform_9ms.yaml";
    ASSERT_NE(scenario.find("type: agc"), std::string::npos);
    ASSERT_EQ(scenario.find("file:"), std::string::npos) << "the case names its AGC file";
    scenario_ = root_ / "configs/scenarios/agc_short.yaml";
    test::write_file(scenario_, shortened);
  }

  test::Outcome run(const fs::path& out) {
    return test::run_farmsim("run " + scenario_.string() + " --transport inproc --quiet " +
                             "--no-plots --out " + out.string());
  }

  test::ScratchDir dir_{"data_root"};
  fs::path root_;
  fs::path scenario_;
};

}  // namespace

TEST_F(DataRoot, VariableMakesRunsReadTheRelocatedConfigs) {
  const fs::path out = dir_.path() / "relocated";
  {
    const DataRootVariable set(root_);
    const test::Outcome o = run(out);
    ASSERT_EQ(o.exit_code, 0) << o.output;
  }
  const std::vector<double> p_ref_kw = power_reference_kw(out);
  ASSERT_GE(p_ref_kw.size(), 20u);
  for (const double p : p_ref_kw) EXPECT_DOUBLE_EQ(p, 4000.0);
}

TEST_F(DataRoot, WithoutTheVariableTheCompiledInRootIsUsed) {
  const fs::path out = dir_.path() / "compiled_in";
  {
    const DataRootVariable unset(std::nullopt);
    const test::Outcome o = run(out);
    ASSERT_EQ(o.exit_code, 0) << o.output;
  }
  const std::vector<double> p_ref_kw = power_reference_kw(out);
  ASSERT_FALSE(p_ref_kw.empty());
  EXPECT_DOUBLE_EQ(p_ref_kw.front(), 3500.0);  // the shipped r(0) = 0
}

TEST_F(DataRoot, VariableNamingAFolderWithoutTheSignalFailsClearly) {
  const fs::path elsewhere = dir_.path() / "empty_install";
  fs::create_directories(elsewhere);
  const fs::path out = dir_.path() / "never";
  const DataRootVariable set(elsewhere);
  const test::Outcome o = run(out);
  EXPECT_EQ(o.exit_code, 2) << o.output;
  const std::string missing = (elsewhere / "configs/signals/agc_test_signal_40min.csv").string();
  for (const std::string& what : {scenario_.string(), std::string("references.power_w"), missing,
                                  std::string("from the environment variable FARM_DATA_ROOT")})
    EXPECT_NE(o.output.find(what), std::string::npos) << "no '" << what << "' in: " << o.output;
  EXPECT_FALSE(fs::exists(out)) << "a results folder was written";
}
