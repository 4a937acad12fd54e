// Bad configs: `farmsim run` exits with code 2, names the file and the key, writes no results.
#include <gtest/gtest.h>

#include <cstdio>
#include <regex>

#include "farmsim_process.h"
#include "paths.h"
#include "scratch_dir.h"

namespace fs = std::filesystem;
using namespace farm;

namespace {
using test::Outcome;
using test::run_farmsim;

class ConfigErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::temp_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    // Local copies of the turbine and controller, so each test can break one of them.
    std::string turbine = test::read_file(test::config("turbines/dtu10mw.yaml"));
    turbine = std::regex_replace(turbine, std::regex("performance_table: (.*)"),
                                 "performance_table: " + test::config("turbines/").string() + "$1");
    test::write_file(dir_ / "turbine.yaml", turbine);
    test::write_file(dir_ / "controller.yaml",
                     test::read_file(test::config("controllers/dtu10mw.yaml")));
    std::string scenario = test::read_file(test::config("scenarios/dtu10mw_quick.yaml"));
    scenario = std::regex_replace(scenario, std::regex("turbine: .*"), "turbine: turbine.yaml");
    scenario =
        std::regex_replace(scenario, std::regex("controller: .*"), "controller: controller.yaml");
    test::write_file(dir_ / "scenario.yaml", scenario);
  }
  void TearDown() override { fs::remove_all(dir_); }

  void edit(const std::string& file, const std::string& pattern, const std::string& replacement) {
    const std::string text = test::read_file(dir_ / file);
    const std::string edited = std::regex_replace(text, std::regex(pattern), replacement);
    ASSERT_NE(text, edited) << "pattern " << pattern << " not found in " << file;
    test::write_file(dir_ / file, edited);
  }

  // Runs the scenario and checks the error contract.
  void expect_error(const std::string& file, const std::string& key, const std::string& what) {
    const fs::path out = dir_ / "results";
    const Outcome o = run_farmsim("run " + (dir_ / "scenario.yaml").string() +
                                  " --quiet --no-plots --out " + out.string());
    EXPECT_EQ(o.exit_code, 2) << o.output;
    EXPECT_NE(o.output.find(file), std::string::npos) << "no file name in: " << o.output;
    EXPECT_NE(o.output.find(key), std::string::npos) << "no key '" << key << "' in: " << o.output;
    EXPECT_NE(o.output.find(what), std::string::npos) << "no '" << what << "' in: " << o.output;
    EXPECT_FALSE(fs::exists(out)) << "a results folder was written";
    EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  }

  fs::path dir_;
};
}  // namespace

TEST_F(ConfigErrors, TheUnbrokenCopyRuns) {
  const fs::path out = dir_ / "results";
  const Outcome o = run_farmsim("run " + (dir_ / "scenario.yaml").string() +
                                " --quiet --no-plots --out " + out.string());
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_TRUE(fs::exists(out / "manifest.json"));
  EXPECT_NE(test::read_file(out / "manifest.json").find("\"complete\": true"), std::string::npos);
}

TEST_F(ConfigErrors, MissingScenarioKey) {
  edit("scenario.yaml", "duration_s: .*\n", "");
  expect_error("scenario.yaml", "duration_s", "missing required key");
}

TEST_F(ConfigErrors, UnknownScenarioKey) {
  edit("scenario.yaml", "duration_s:", "durashun_s: 5\nduration_s:");
  expect_error("scenario.yaml", "durashun_s", "unknown key");
}

TEST_F(ConfigErrors, DurationNotAWholeNumberOfSteps) {
  edit("scenario.yaml", "duration_s: .*", "duration_s: 10.025");
  expect_error("scenario.yaml", "duration_s", "whole number of control steps");
}

TEST_F(ConfigErrors, NegativeSeed) {
  edit("scenario.yaml", "seed: .*", "seed: -3");
  expect_error("scenario.yaml", "seed", "non-negative integer");
}

TEST_F(ConfigErrors, NegativeRotorRadius) {
  edit("turbine.yaml", "radius_m: .*", "radius_m: -89.2");
  expect_error("turbine.yaml", "rotor.radius_m", "expected a finite number > 0");
}

TEST_F(ConfigErrors, NonNumericTowerFrequency) {
  edit("turbine.yaml", "fore_aft_frequency_hz: .*", "fore_aft_frequency_hz: fast");
  expect_error("turbine.yaml", "tower.fore_aft_frequency_hz", "got 'fast'");
}

TEST_F(ConfigErrors, MissingTowerBlock) {
  edit("turbine.yaml", "tower:\n(  .*\n)+", "");
  expect_error("turbine.yaml", "tower", "missing required key");
}

TEST_F(ConfigErrors, EfficiencyAboveOne) {
  edit("turbine.yaml", "generator_efficiency: .*", "generator_efficiency: 1.2");
  expect_error("turbine.yaml", "drivetrain.generator_efficiency", "<= 1");
}

TEST_F(ConfigErrors, MissingPerformanceTable) {
  edit("turbine.yaml", "performance_table: .*", "performance_table: no_such_table.csv");
  expect_error("no_such_table.csv", "file", "does not exist");
}

TEST_F(ConfigErrors, GainScheduleLengthMismatch) {
  edit("controller.yaml", "kp_s: \\[[^,]*, ", "kp_s: [");
  expect_error("controller.yaml", "pitch.gain_schedule.kp_s", "as many values as pitch_rad");
}

TEST_F(ConfigErrors, FinePitchOutsideActuatorRange) {
  edit("controller.yaml", "fine_pitch_deg: .*", "fine_pitch_deg: -20");
  expect_error("controller.yaml", "pitch.fine_pitch_deg", ">= -1");
}

TEST_F(ConfigErrors, YamlSyntaxError) {
  edit("scenario.yaml", "seed: .*", "seed: [1, 2");
  expect_error("scenario.yaml", "line", "YAML syntax error");
}

TEST_F(ConfigErrors, ThrustLoopDampingRatioNotPositive) {
  edit("controller.yaml", "damping_ratio: 0.7  ", "damping_ratio: 0.0  ");
  expect_error("controller.yaml", "thrust_control.damping_ratio", "> 0");
}

TEST_F(ConfigErrors, ThrustModelGainNotPositive) {
  edit("controller.yaml", "a_n_per_w_s: 0.0937318", "a_n_per_w_s: -0.09");
  expect_error("controller.yaml", "thrust_control.identified.a_n_per_w_s", "> 0");
}

TEST_F(ConfigErrors, UnknownThrustModelPreset) {
  edit("controller.yaml", "model: identified", "model: guessed");
  expect_error("controller.yaml", "thrust_control.model", "one of {identified, paper}");
}

TEST_F(ConfigErrors, NonFinitePowerReferenceInScenario) {
  edit(
      "scenario.yaml", "wind:",
      "references:\n  power_w: {type: steps, initial: 5.0e6, times_s: [10], values: [nan]}\nwind:");
  expect_error("scenario.yaml", "references.power_w", "finite");
}

TEST_F(ConfigErrors, RepeatedKeyIsAnError) {
  // yaml-cpp reads the first of two equal keys: the second, the one a user just added, would be
  // ignored without a word.
  edit("scenario.yaml", "seed: .*", "seed: 1\nseed: 2");
  expect_error("scenario.yaml", "seed", "a repeated key");
}

TEST_F(ConfigErrors, RepeatedNestedKeyIsAnError) {
  edit("turbine.yaml", "radius_m: (.*)", "radius_m: $1\n  radius_m: 80.0");
  expect_error("turbine.yaml", "rotor.radius_m", "a repeated key");
}

TEST_F(ConfigErrors, AComplexKeyIsAnErrorNamingWhere) {
  // A '? ' key holding a mapping made yaml-cpp's string conversion throw past the loaders
  // (found by fuzz_floris); the tree check names the file and the mapping instead.
  edit("turbine.yaml", "radius_m: (.*)", "radius_m: $1\n  ? {a: 1}\n  : 2");
  expect_error("turbine.yaml", "rotor", "expected plain keys, found a mapping used as a key");
}

TEST_F(ConfigErrors, SecondYamlDocumentIsAnError) {
  edit("scenario.yaml", "seed: .*", "seed: 1\n---\nseed: 2");
  expect_error("scenario.yaml", "top level", "expected one YAML document, found 2");
}

TEST_F(ConfigErrors, AStrayCommaBeforeTheMappingIsAnErrorNotAHang) {
  // yaml-cpp 0.7's YAML::LoadAll never returns on this (found by fuzz_turbine): the loader
  // counts documents on their markers and parses the one with YAML::Load.
  const std::string text = test::read_file(dir_ / "turbine.yaml");
  test::write_file(dir_ / "turbine.yaml", "," + text);
  expect_error("turbine.yaml", "top level", "expected a YAML mapping");
}

TEST_F(ConfigErrors, DirectoryGivenAsController) {
  fs::create_directories(dir_ / "controllers");
  edit("scenario.yaml", "controller: .*", "controller: controllers");
  expect_error("controllers", "file", "is a directory, expected a YAML file");
}

TEST_F(ConfigErrors, DeviceGivenAsPerformanceTable) {
  edit("turbine.yaml", "performance_table: .*", "performance_table: /dev/zero");
  expect_error("/dev/zero", "file", "is not a regular file");
}

TEST_F(ConfigErrors, AControllerNameTooLongForTheSystemSaysSo) {
  const std::string name(300, 'c');
  edit("scenario.yaml", "controller: .*", "controller: " + name + ".yaml");
  expect_error(name, "file", "cannot be looked up: File name too long");
}

TEST_F(ConfigErrors, NegativeWindInASingleTurbineScenario) {
  edit("scenario.yaml", "values: .*", "values: [-13.0, 10.0]");
  expect_error("scenario.yaml", "wind", "expected a wind speed in [0, 50] m/s at every time");
}

TEST_F(ConfigErrors, HugeWindIsRefusedAtLoad) {
  edit("scenario.yaml", "initial: .*", "initial: 1.0e9");
  expect_error("scenario.yaml", "wind", "expected a wind speed in [0, 50] m/s");
}

TEST_F(ConfigErrors, PowerCoefficientAboveBetzIsRefusedAtLoad) {
  const fs::path table = dir_ / "table.csv";
  std::string text = test::read_file(test::config("turbines/dtu10mw_performance.csv"));
  // The first data row after the header: pitch,tsr,cp,... -> cp 5.0.
  const auto header = text.find("pitch_deg,tsr,cp,ct,cq\n");
  ASSERT_NE(header, std::string::npos);
  const auto row = header + std::string("pitch_deg,tsr,cp,ct,cq\n").size();
  const auto c1 = text.find(',', row), c2 = text.find(',', c1 + 1), c3 = text.find(',', c2 + 1);
  text.replace(c2 + 1, c3 - c2 - 1, "5.0");
  test::write_file(table, text);
  edit("turbine.yaml", "performance_table: .*", "performance_table: " + table.string());
  expect_error("table.csv", "power coefficient", "the Betz limit), got 5");
}

TEST_F(ConfigErrors, RunPastTheBudgetIsRefusedWithTheFigures) {
  edit("scenario.yaml", "duration_s: .*", "duration_s: 9000000");
  expect_error("scenario.yaml", "duration_s", "past the budget");
  const Outcome o = run_farmsim("run " + (dir_ / "scenario.yaml").string() +
                                " --quiet --no-plots --out " + (dir_ / "r").string());
  EXPECT_NE(o.output.find("1.8e+08 steps"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("--force"), std::string::npos) << o.output;
}

TEST_F(ConfigErrors, HostileCsvCellIsShortenedAndStripped) {
  const fs::path csv = dir_ / "wind.csv";
  test::write_file(csv, "time_s,wind_m_s\n0,9\n10,\x1b[2J" + std::string(5000, 'A') + "\n");
  edit("scenario.yaml", "wind:\n(  .*\n)+",
       "wind: {type: csv, file: " + csv.string() + ", column: wind_m_s}\n");
  const Outcome o = run_farmsim("run " + (dir_ / "scenario.yaml").string() +
                                " --quiet --no-plots --out " + (dir_ / "r").string());
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_EQ(o.output.find('\x1b'), std::string::npos) << "an escape sequence reached the terminal";
  EXPECT_NE(o.output.find("\\x1b[2J"), std::string::npos) << o.output;
  EXPECT_LT(o.output.size(), 1000u) << "the 5000-character cell was echoed whole";
}

// A key that names a file names another file: never the file it is in, nor one further up the
// chain being read (which would otherwise be read as what it is not, or without end).
TEST_F(ConfigErrors, ControllerNamingTheScenarioItselfIsRefused) {
  edit("scenario.yaml", "controller: .*", "controller: scenario.yaml");
  expect_error(
      "scenario.yaml", "controller",
      "refers to " + (dir_ / "scenario.yaml").string() + " itself (expected a controller file)");
}

TEST_F(ConfigErrors, TurbineNamingTheScenarioItselfIsRefused) {
  edit("scenario.yaml", "turbine: .*", "turbine: ./scenario.yaml");
  expect_error("scenario.yaml", "turbine", "itself (expected a turbine file)");
}

TEST_F(ConfigErrors, PerformanceTableNamingItsTurbineFileIsRefused) {
  edit("turbine.yaml", "performance_table: .*", "performance_table: turbine.yaml");
  expect_error("turbine.yaml", "performance_table",
               "turbine.yaml itself (expected a performance table CSV file)");
}

TEST_F(ConfigErrors, WindSignalNamingTheScenarioItselfIsRefused) {
  edit("scenario.yaml", "wind:\n(  .*\n)+",
       "wind: {type: csv, file: scenario.yaml, column: wind_m_s}\n");
  expect_error("scenario.yaml", "wind.file", "itself (expected a signal CSV file)");
}

TEST_F(ConfigErrors, FarmChainBackToTheScenarioIsRefused) {
  // scenario.yaml -> farm.yaml -> (a turbine type given as a path) scenario.yaml.
  std::string farm = test::read_file(test::config("farms/row3_7d.yaml"));
  farm = std::regex_replace(farm, std::regex("turbine_library: \\S+"),
                            "turbine_library: " + test::config("turbines").string());
  farm = std::regex_replace(farm, std::regex("\\{type: dtu10mw, x_m: 0.0"),
                            "{type: ./scenario.yaml, x_m: 0.0");
  test::write_file(dir_ / "farm.yaml", farm);
  const fs::path scenario = test::scenario_copy("farm_row3_quick.yaml", dir_, "scenario.yaml");
  edit("scenario.yaml", "farm: .*", "farm: farm.yaml");
  expect_error("farm.yaml", "turbines[0].type",
               "refers to " + (dir_ / "scenario.yaml").string() +
                   ", which is being read already (" + scenario.string() + " -> " +
                   (dir_ / "farm.yaml").string() + " -> " + (dir_ / "scenario.yaml").string() +
                   "; expected a turbine file)");
}

TEST_F(ConfigErrors, FarmNamingTheScenarioItselfIsRefused) {
  test::scenario_copy("farm_row3_quick.yaml", dir_, "scenario.yaml");
  edit("scenario.yaml", "farm: .*", "farm: scenario.yaml");
  expect_error("scenario.yaml", "farm", "itself (expected a farm file)");
}

TEST_F(ConfigErrors, ControllerNamingTheFarmIsRefusedAsAController) {
  // Not a cycle, only a wrong file: the controller loader's own error, as before.
  test::scenario_copy("farm_row3_quick.yaml", dir_, "scenario.yaml");
  edit("scenario.yaml", "controller: .*",
       "controller: " + test::config("farms/row3_7d.yaml").string());
  const Outcome o =
      run_farmsim("run " + (dir_ / "scenario.yaml").string() +
                  " --transport inproc --quiet --no-plots --out " + (dir_ / "r").string());
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_EQ(o.output.find("being read already"), std::string::npos) << o.output;
}

TEST(StudyRedistribution, WritesBothRunsAndTheComparison) {
  const auto dir = test::temp_dir("study_redistribution");
  const Outcome o = run_farmsim("study redistribution " +
                                test::config("scenarios/farm_row5_damaged_upstream.yaml").string() +
                                " --no-plots --out " + (dir / "study").string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const std::string csv = test::read_file(dir / "study" / "comparison.csv");
  EXPECT_NE(csv.find("\nwith_redistribution,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nwithout_redistribution,"), std::string::npos) << csv;
  EXPECT_TRUE(fs::exists(dir / "study" / "with_redistribution" / "manifest.json"));
  EXPECT_TRUE(fs::exists(dir / "study" / "without_redistribution" / "farm.csv"));
  fs::remove_all(dir);
}

TEST(StudyRedistribution, NeedsAFarmController) {
  const auto dir = test::temp_dir("study_no_fc");
  const Outcome o = run_farmsim("study redistribution " +
                                test::config("scenarios/farm_row5_derate_upstream.yaml").string() +
                                " --no-plots --out " + (dir / "study").string());
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("farm_controller"), std::string::npos) << o.output;
  fs::remove_all(dir);
}

// An argument the command line does not know, or a missing one, is bad input like a bad config:
// exit 2 with CLI11's message (not CLI11's own exit codes, 105 and 106).
TEST(CommandLineErrors, UnknownOptionExitsTwo) {
  const Outcome o = run_farmsim("run " + test::config("scenarios/paper_uniform_9ms.yaml").string() +
                                " --no-such-option 1");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("--no-such-option"), std::string::npos) << o.output;
}

TEST(CommandLineErrors, MissingSubcommandAndBadValueExitTwo) {
  EXPECT_EQ(run_farmsim("").exit_code, 2);
  const Outcome o = run_farmsim("run x.yaml --dds nosuchvendor");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("nosuchvendor"), std::string::npos) << o.output;
  EXPECT_EQ(run_farmsim("--help").exit_code, 0);
}
