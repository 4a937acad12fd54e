// Determinism: the same scenario gives the same output hash; another seed another one.
#include <gtest/gtest.h>

#include <regex>

#include "farmsim/lib/simulation.h"
#include "paths.h"

using namespace farm;

namespace {
std::uint64_t run_hash(const std::filesystem::path& scenario) {
  return sim::run_scenario(sim::load_scenario(scenario)).series.hash();
}

// The turbulent scenario shortened to 120 s, with a given seed, in a temporary folder.
std::filesystem::path turbulent_with_seed(const std::string& seed) {
  static const auto dir = test::temp_dir("determinism");
  const auto p = test::scenario_copy("dtu10mw_turbulent.yaml", dir, "seed_" + seed + ".yaml");
  std::string text = test::read_file(p);
  text = std::regex_replace(text, std::regex("seed: [0-9]+"), "seed: " + seed);
  text = std::regex_replace(text, std::regex("duration_s: [0-9]+"), "duration_s: 120");
  test::write_file(p, text);
  return p;
}
}  // namespace

TEST(Determinism, SameScenarioTwiceGivesTheSameOutputHash) {
  const auto p = turbulent_with_seed("7");
  const auto a = run_hash(p);
  const auto b = run_hash(p);
  std::filesystem::remove(p);
  EXPECT_EQ(a, b);
}

TEST(Determinism, AnotherSeedGivesAnotherOutputHash) {
  const auto p7 = turbulent_with_seed("7");
  const auto p8 = turbulent_with_seed("8");
  const auto a = run_hash(p7), b = run_hash(p8);
  std::filesystem::remove(p7);
  std::filesystem::remove(p8);
  EXPECT_NE(a, b);
}

TEST(Determinism, TurbulentRunIsTurbulent) {
  const auto p = turbulent_with_seed("7");
  const auto r = sim::run_scenario(sim::load_scenario(p));
  std::filesystem::remove(p);
  const auto& wind = r.series.column("Wind_m_s");
  double lo = wind[0], hi = wind[0];
  for (double w : wind) lo = std::min(lo, w), hi = std::max(hi, w);
  EXPECT_GT(hi - lo, 1.0);  // TI 10 % at 11 m/s
  EXPECT_GT(r.summary["channels"]["BldPitch_deg"]["std"].get<double>(), 0.1);
}
