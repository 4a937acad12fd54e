// Determinism: the same scenario gives the same output hash; another seed another one.
#include <gtest/gtest.h>

#include <regex>

#include "farmsim/lib/simulation.h"
#include "paths.h"
#include "scratch_dir.h"

using namespace farm;

namespace {
std::uint64_t run_hash(const std::filesystem::path& scenario) {
  return sim::run_scenario(sim::load_scenario(scenario), sim::SeriesOutput::in_memory())
      .series.hash();
}

// The turbulent scenario shortened to 120 s, with a given seed, in `dir`.
std::filesystem::path turbulent_with_seed(const std::filesystem::path& dir,
                                          const std::string& seed) {
  const auto p = test::scenario_copy("dtu10mw_turbulent.yaml", dir, "seed_" + seed + ".yaml");
  std::string text = test::read_file(p);
  text = std::regex_replace(text, std::regex("seed: [0-9]+"), "seed: " + seed);
  text = std::regex_replace(text, std::regex("duration_s: [0-9]+"), "duration_s: 120");
  test::write_file(p, text);
  return p;
}
}  // namespace

TEST(Determinism, SameScenarioTwiceGivesTheSameOutputHash) {
  const test::ScratchDir dir("determinism");
  const auto p = turbulent_with_seed(dir.path(), "7");
  const auto a = run_hash(p);
  const auto b = run_hash(p);
  EXPECT_EQ(a, b);
}

TEST(Determinism, AnotherSeedGivesAnotherOutputHash) {
  const test::ScratchDir dir("determinism");
  const auto p7 = turbulent_with_seed(dir.path(), "7");
  const auto p8 = turbulent_with_seed(dir.path(), "8");
  const auto a = run_hash(p7), b = run_hash(p8);
  EXPECT_NE(a, b);
}

TEST(Determinism, TurbulentRunIsTurbulent) {
  const test::ScratchDir dir("determinism");
  const auto r = sim::run_scenario(sim::load_scenario(turbulent_with_seed(dir.path(), "7")),
                                   sim::SeriesOutput::in_memory());
  const auto& wind = r.series.column("Wind_m_s");
  double lo = wind[0], hi = wind[0];
  for (double w : wind) lo = std::min(lo, w), hi = std::max(hi, w);
  EXPECT_GT(hi - lo, 1.0);  // TI 10 % at 11 m/s
  EXPECT_GT(r.summary["channels"]["BldPitch_deg"]["std"].get<double>(), 0.1);
}
