// The thrust-margin study: more margin, less time above the limit and a lower peak, paid in
// energy; its CSV; a scenario without a limit refused naming the key.
#include <gtest/gtest.h>

#include <stdexcept>

#include "farmsim/lib/scenario.h"
#include "farmsim/lib/study_thrust_margin.h"
#include "paths.h"
#include "scratch_dir.h"

using namespace farm;

namespace {
sim::Scenario turbulent(const test::ScratchDir& dir, bool with_limit) {
  const auto file = dir.path() / "s.yaml";
  test::write_file(
      file, "name: margin_study\nturbine: " + test::config("turbines/dtu10mw.yaml").string() +
                "\ncontroller: " + test::config("controllers/dtu10mw.yaml").string() +
                "\nduration_s: 200\ncontrol_step_s: 0.05\nseed: 3\n"
                "wind: {type: turbulent, mean_m_s: 11.0, turbulence_intensity: 0.1}\n" +
                (with_limit ? "references: {thrust_limit_n: 450.0e3}\n" : ""));
  return sim::load_scenario(file);
}
}  // namespace

TEST(ThrustMarginStudy, MoreMarginLessExceedanceAndLessEnergy) {
  test::ScratchDir dir("margin_study");
  const auto rows =
      sim::run_thrust_margin_study(turbulent(dir, true), {0.05}, dir.path() / "out", false);
  ASSERT_EQ(rows.size(), 2u);  // margin 0 is always run: the energy reference
  EXPECT_EQ(rows[0].margin, 0.0);
  EXPECT_EQ(rows[0].energy_lost_MWh, 0.0);
  EXPECT_GT(rows[0].time_above_limit_s, rows[1].time_above_limit_s);
  EXPECT_GT(rows[0].peak_ratio, rows[1].peak_ratio);
  EXPECT_GT(rows[1].energy_lost_MWh, 0.0);
  EXPECT_GE(rows[0].tower_del_kNm, rows[1].tower_del_kNm);
  const std::string csv = test::read_file(dir.path() / "out" / "thrust_margin.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "margin,peak_thrust_over_limit,time_above_limit_s,time_above_2pct_s,"
            "fraction_above_2pct,tower_base_DEL_kNm,energy_MWh,energy_lost_MWh");
}

TEST(ThrustMarginStudy, NeedsAThrustLimitAndMarginsInRange) {
  test::ScratchDir dir("margin_study");
  try {
    sim::run_thrust_margin_study(turbulent(dir, false), {0.03}, dir.path() / "out", false);
    FAIL() << "expected a refusal";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("references.thrust_limit_n"), std::string::npos);
  }
  EXPECT_THROW(sim::run_thrust_margin_study(turbulent(dir, true), {0.6}, dir.path() / "out", false),
               std::invalid_argument);
}
