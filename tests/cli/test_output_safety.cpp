// farmsim only ever removes what it made: results, staging, previous-results and log folders are
// recognised by what farmsim wrote, never by a name a user may own; every folder-writing command
// refuses a folder it did not create unless --force; options that do not apply are refused.
#include <gtest/gtest.h>

#include <regex>

#include "farmsim_process.h"
#include "paths.h"

namespace fs = std::filesystem;
using namespace farm;
using test::Outcome;
using test::run_farmsim;

namespace {

class OutputSafety : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::temp_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A user's file, with content the test checks afterwards.
  fs::path user_file(const fs::path& folder, const std::string& name = "thesis.txt") {
    fs::create_directories(folder);
    test::write_file(folder / name, "three years of work\n");
    return folder / name;
  }
  static void expect_intact(const fs::path& file) {
    ASSERT_TRUE(fs::exists(file)) << file << " was deleted";
    EXPECT_EQ(test::read_file(file), "three years of work\n");
  }
  Outcome run_quick(const fs::path& out, const std::string& extra = "") {
    return run_farmsim("run " + test::config("scenarios/dtu10mw_quick.yaml").string() +
                       " --quiet --no-plots --out " + out.string() + " " + extra);
  }

  fs::path dir_;
};

TEST_F(OutputSafety, AUserFolderNamedLikeTheStagingFolderIsLeftAlone) {
  const fs::path thesis = user_file(dir_ / "D1.partial");
  const Outcome o = run_quick(dir_ / "D1");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  expect_intact(thesis);
  EXPECT_TRUE(fs::exists(dir_ / "D1" / "manifest.json"));
}

TEST_F(OutputSafety, AUserFolderNamedLikeThePreviousResultsIsLeftAlone) {
  const fs::path thesis = user_file(dir_ / "D2.old");
  ASSERT_EQ(run_quick(dir_ / "D2").exit_code, 0);
  ASSERT_EQ(run_quick(dir_ / "D2").exit_code, 0);  // replaces D2, its own results
  expect_intact(thesis);
  // Nothing of farmsim's own is left beside the results.
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_TRUE(e.path().filename() == "D2" || e.path().filename() == "D2.old") << e.path();
}

TEST_F(OutputSafety, AFolderWithSomeoneElsesManifestIsNotReplaced) {
  const fs::path app = dir_ / "webapp";
  const fs::path thesis = user_file(app, "index.html");
  test::write_file(app / "manifest.json", "{\"name\": \"my web app\", \"start_url\": \".\"}\n");
  const Outcome o = run_quick(app);
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("--out"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("no manifest.json written by farmsim"), std::string::npos) << o.output;
  expect_intact(thesis);
  EXPECT_NE(test::read_file(app / "manifest.json").find("my web app"), std::string::npos);
}

TEST_F(OutputSafety, AResultsFolderHoldingAUsersFileIsNotReplaced) {
  ASSERT_EQ(run_quick(dir_ / "R").exit_code, 0);
  const fs::path notes = user_file(dir_ / "R", "notes.txt");
  const Outcome o = run_quick(dir_ / "R");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("notes.txt"), std::string::npos) << o.output;
  expect_intact(notes);
}

TEST_F(OutputSafety, TheManifestSaysFarmsimWroteIt) {
  ASSERT_EQ(run_quick(dir_ / "R").exit_code, 0);
  const std::string m = test::read_file(dir_ / "R" / "manifest.json");
  EXPECT_NE(m.find("\"generator\": \"farmsim\""), std::string::npos) << m;
  EXPECT_NE(m.find("\"format_version\": 1"), std::string::npos) << m;
  EXPECT_NE(m.find("\"run_id\": \"dtu10mw_quick-inproc-"), std::string::npos) << m;
  EXPECT_NE(m.find("\"timeseries.csv\""), std::string::npos) << "files not listed: " << m;
}

TEST_F(OutputSafety, AScenarioNameCannotLeaveTheResultsFolder) {
  std::string s = test::read_file(test::config("scenarios/dtu10mw_quick.yaml"));
  s = std::regex_replace(s, std::regex("name: .*"), "name: ../../escaped");
  s = std::regex_replace(s, std::regex("\\.\\./turbines"), test::config("turbines").string());
  s = std::regex_replace(s, std::regex("\\.\\./controllers"), test::config("controllers").string());
  test::write_file(dir_ / "scenario.yaml", s);
  fs::create_directories(dir_ / "work");
  const std::string cmd = "cd " + (dir_ / "work").string() + " && " + std::string(FARMSIM_EXE) +
                          " run " + (dir_ / "scenario.yaml").string() + " --quiet --no-plots";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_FALSE(fs::exists(dir_ / "escaped"));
  EXPECT_FALSE(fs::exists(dir_.parent_path() / "escaped"));
  ASSERT_TRUE(fs::is_directory(dir_ / "work" / "results"));
  int folders = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "work" / "results")) {
    ++folders;
    EXPECT_EQ(e.path().filename().string().find('/'), std::string::npos);
    EXPECT_TRUE(fs::exists(e.path() / "manifest.json"));
  }
  EXPECT_EQ(folders, 1);
}

TEST_F(OutputSafety, AStudyRefusesAFolderItDidNotCreateUnlessForced) {
  const fs::path mine = user_file(dir_ / "study", "table2.csv");
  const Outcome o =
      run_farmsim("study thrust-margin " + test::config("scenarios/dtu10mw_quick.yaml").string() +
                  " --no-plots --margins 0 --out " + (dir_ / "study").string());
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("--force"), std::string::npos) << o.output;
  expect_intact(mine);
}

TEST_F(OutputSafety, AnImportDoesNotOverwriteAUsersFile) {
  const fs::path mine = user_file(dir_, "signal.csv");
  test::write_file(dir_ / "in.csv", "time_s,p\n0,1\n1,2\n");
  const std::string args =
      "import-signal " + (dir_ / "in.csv").string() + " --column p --out " + mine.string();
  const Outcome o = run_farmsim(args);
  EXPECT_EQ(o.exit_code, 2) << o.output;
  expect_intact(mine);
  ASSERT_EQ(run_farmsim(args + " --force").exit_code, 0);
  EXPECT_NE(test::read_file(mine).find("farmsim import-signal"), std::string::npos);
  EXPECT_EQ(run_farmsim(args).exit_code, 0) << "farmsim's own output is replaced";
}

TEST(CommandOptions, PhysicalOptionsRefuseNanNegativesAndHugeValues) {
  const std::string scenario = test::config("scenarios/dtu10mw_quick.yaml").string();
  for (const std::string& args : std::vector<std::string>{
           "trim " + scenario + " --wind-speed nan", "trim " + scenario + " --wind-speed -3",
           "identify --to-w 1e30", "identify --wind-speed nan", "identify --from-wind -1",
           "identify --from-wind 12 --to-wind 8", "tune-estimator " + scenario + " --damping nan",
           "tune-estimator " + scenario + " --natural-frequency 1e30",
           "tune-estimator " + scenario + " --wind-speed -9"}) {
    const Outcome o = run_farmsim(args);
    EXPECT_EQ(o.exit_code, 2) << args << "\n" << o.output;
    EXPECT_NE(o.output.find("expected"), std::string::npos) << args << "\n" << o.output;
  }
}

TEST(CommandOptions, ASweepIsCountedBeforeItIsAllocated) {
  const Outcome o = run_farmsim("steady " + test::config("farms/row5_7d.yaml").string() +
                                " --wind-speed 1:30:1e-9 --direction 270");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("more than the 100000 a sweep may have"), std::string::npos) << o.output;
}

TEST(CommandOptions, OptionsThatDoNotApplyAreRefused) {
  const std::string single = test::config("scenarios/dtu10mw_quick.yaml").string();
  const std::string farm = test::config("scenarios/farm_row3_quick.yaml").string();
  for (const std::string& args : std::vector<std::string>{
           "run " + single + " --real-time", "run " + single + " --dds fast",
           "run " + farm + " --transport inproc --inject-agent-crash 1:5",
           "run " + farm + " --transport inproc --network peers --peers 10.0.0.1",
           "run " + farm + " --inject-agent-crash 99:5"}) {
    const Outcome o = run_farmsim(args + " --quiet --no-plots --out /nonexistent/never");
    EXPECT_EQ(o.exit_code, 2) << args << "\n" << o.output;
  }
}

}  // namespace

namespace {

// A farm scenario copy whose farm and controller paths point back at configs/.
fs::path farm_scenario_copy(const fs::path& dir, const std::string& extra_references) {
  std::string s = test::read_file(test::config("scenarios/farm_row3_quick.yaml"));
  s = std::regex_replace(s, std::regex("farm: \\.\\./farms/"),
                         "farm: " + test::config("farms").string() + "/");
  s = std::regex_replace(s, std::regex("controller: \\.\\./controllers/"),
                         "controller: " + test::config("controllers").string() + "/");
  s = std::regex_replace(s, std::regex("  turbines:\n"), "  turbines:\n" + extra_references);
  test::write_file(dir / "farm_scenario.yaml", s);
  return dir / "farm_scenario.yaml";
}

TEST_F(OutputSafety, ATurbineListedTwiceInTheReferencesIsAnError) {
  const fs::path s =
      farm_scenario_copy(dir_, "    - id: 1\n      power_w: {type: constant, value: 2.0e6}\n");
  const Outcome o = run_farmsim("run " + s.string() + " --transport inproc --quiet --no-plots");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("references.turbines"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("a second time"), std::string::npos) << o.output;
}

TEST_F(OutputSafety, AMissingFlorisTurbineLibraryIsAnError) {
  std::string f = test::read_file(test::config("farms/floris_row3_dtu10mw.yaml"));
  f = std::regex_replace(f, std::regex("turbine_library_path: .*"),
                         "turbine_library_path: no_such_library");
  test::write_file(dir_ / "floris.yaml", f);
  const Outcome o =
      run_farmsim("steady " + (dir_ / "floris.yaml").string() + " --wind-speed 9 --direction 270");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("farm.turbine_library_path"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("an existing folder"), std::string::npos) << o.output;
}

}  // namespace

namespace {

TEST_F(OutputSafety, DeployDoesNotOverwriteAUsersReadme) {
  const fs::path readme = user_file(dir_ / "deployment", "README.md");
  const std::string args = "deploy compose " +
                           test::config("scenarios/farm_row3_quick.yaml").string() + " --out " +
                           (dir_ / "deployment").string();
  const Outcome o = run_farmsim(args);
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("--force"), std::string::npos) << o.output;
  expect_intact(readme);
  EXPECT_FALSE(fs::exists(dir_ / "deployment" / "compose.yaml"));
  // A folder farmsim made is its own to rewrite.
  ASSERT_EQ(run_farmsim(args + "2").exit_code, 0);
  EXPECT_EQ(run_farmsim(args + "2").exit_code, 0);
}

TEST_F(OutputSafety, AScenarioFileNamedWithSpacesGivesAValidConfigMapKey) {
  // Kubernetes keys allow letters, digits, '-', '_' and '.': no space, no other letter.
  fs::create_directories(dir_ / "configs" / "scenarios");
  fs::copy(test::config("farms"), dir_ / "configs" / "farms", fs::copy_options::recursive);
  fs::copy(test::config("controllers"), dir_ / "configs" / "controllers",
           fs::copy_options::recursive);
  fs::copy(test::config("turbines"), dir_ / "configs" / "turbines", fs::copy_options::recursive);
  const fs::path s = dir_ / "configs" / "scenarios" / "my farm \xc3\xa9t\xc3\xa9.yaml";
  fs::copy_file(test::config("scenarios/farm_row3_quick.yaml"), s);
  const Outcome o = run_farmsim("deploy k8s '" + s.string() + "' --out " + (dir_ / "k8s").string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const std::string manifests = test::read_file(dir_ / "k8s" / "farm.yaml");
  std::smatch key;
  ASSERT_TRUE(std::regex_search(manifests, key, std::regex("\n  ([^ \n:]*\\.yaml): \\|")))
      << manifests.substr(0, 2000);
  EXPECT_TRUE(std::regex_match(key[1].str(), std::regex("[-._a-zA-Z0-9]+"))) << key[1];
  EXPECT_NE(manifests.find("subPath: " + key[1].str()), std::string::npos);
}

}  // namespace
