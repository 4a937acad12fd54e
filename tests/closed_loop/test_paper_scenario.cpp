// The seed paper's case on our plant: paper_uniform_9ms and the Table II trend.
#include <gtest/gtest.h>

#include <cmath>

#include "farmsim/lib/simulation.h"
#include "farmsim/lib/study_table2.h"
#include "paths.h"

using namespace farm;

namespace {
const sim::Scenario& paper_scenario() {
  static const sim::Scenario s =
      sim::load_scenario(test::config("scenarios/paper_uniform_9ms.yaml"));
  return s;
}
const sim::RunResult& paper_run() {
  static const sim::RunResult r =
      sim::run_scenario(paper_scenario(), sim::SeriesOutput::in_memory());
  return r;
}
constexpr double kFirstTransient_s = 60.0;
}  // namespace

TEST(PaperUniform9ms, ThrustHeldAtTheLimit) {
  const auto& ts = paper_run().series;
  const auto& t = ts.column("Time_s");
  const auto& f = ts.column("RotThrust_kN");
  const auto& lim = ts.column("ThrustLim_kN");
  const auto& mode = ts.column("Mode");
  const double dt = t[1] - t[0];
  double above_s = 0, sum = 0;
  long n_tracking = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < kFirstTransient_s) continue;
    if (f[i] > 1.02 * lim[i]) above_s += dt;
    if (mode[i] == 1.0) sum += f[i], ++n_tracking;
  }
  EXPECT_LE(above_s, 30.0);
  ASSERT_GT(n_tracking, 1000);  // the limit is active for most of the run
  EXPECT_NEAR(sum / n_tracking / 450.0, 1.0, 0.005);
}

TEST(PaperUniform9ms, ReturnsToPowerTrackingWithUExactlyZero) {
  const auto& ts = paper_run().series;
  const auto& mode = ts.column("Mode");
  const auto& u = ts.column("u_kW");
  const auto& p_ref = ts.column("PwrRef_kW");
  const auto& p_dem = ts.column("PwrDem_kW");
  // The reference dips to about 3.04 MW around t = 1280 s, where 450 kN is not reached: the
  // loop must open there, and u must be exactly zero while it is open.
  bool returned = false;
  for (std::size_t i = 1; i < mode.size(); ++i) {
    if (mode[i - 1] == 1.0 && mode[i] == 0.0) returned = true;
    if (mode[i] == 0.0) {
      ASSERT_EQ(u[i], 0.0) << "row " << i;
      ASSERT_EQ(p_dem[i], p_ref[i]) << "row " << i;
    }
  }
  EXPECT_TRUE(returned);
  EXPECT_GT(paper_run().summary["turbines"][0]["mode_switches"].get<long>(), 0);
}

TEST(PaperUniform9ms, NoChattering) {
  EXPECT_LT(paper_run().summary["turbines"][0]["mode_switches"].get<long>(), 20);
}

TEST(PaperUniform9ms, PowerTracksTheReferenceWhileTheLimitIsInactive) {
  const auto& ts = paper_run().series;
  const auto& mode = ts.column("Mode");
  const auto& p = ts.column("GenPwr_kW");
  const auto& p_ref = ts.column("PwrRef_kW");
  int checked = 0;
  for (std::size_t i = 200; i < mode.size(); ++i) {
    // Well inside a power-tracking stretch (open for the last 60 s of rows at 0.1 s).
    bool open = true;
    for (std::size_t j = i - 200; j <= i && open; ++j) open = mode[j] == 0.0;
    if (!open) continue;
    EXPECT_NEAR(p[i], p_ref[i], 0.02 * p_ref[i]) << "row " << i;
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

TEST(PaperUniform9ms, UnconstrainedRunNeverTouchesTheReference) {
  sim::Scenario s = paper_scenario();
  s.thrust_limit_n = core::make_constant(2000e3);  // above any thrust the run reaches
  const auto r = sim::run_scenario(s, sim::SeriesOutput::in_memory());
  const auto& u = r.series.column("u_kW");
  const auto& p_ref = r.series.column("PwrRef_kW");
  const auto& p_dem = r.series.column("PwrDem_kW");
  const auto& mode = r.series.column("Mode");
  for (std::size_t i = 0; i < u.size(); ++i) {
    ASSERT_EQ(u[i], 0.0) << "row " << i;
    ASSERT_EQ(p_dem[i], p_ref[i]) << "row " << i;
    ASSERT_EQ(mode[i], 0.0) << "row " << i;
  }
  EXPECT_EQ(r.summary["turbines"][0]["mode_switches"].get<long>(), 0);
}

TEST(PaperTable2, ThrustReductionAndPowerLossGrowTogetherAtThePapersRate) {
  const auto dir = test::temp_dir("table2");
  const auto rows = sim::run_table2(paper_scenario(), {500e3, 475e3, 450e3, 425e3}, dir, false);
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_TRUE(std::isnan(rows[0].thrust_ref_kN));
  for (std::size_t i = 2; i < rows.size(); ++i) {
    EXPECT_GT(rows[i].thrust_reduction_pct, rows[i - 1].thrust_reduction_pct);
    EXPECT_GT(rows[i].max_power_loss_MW, rows[i - 1].max_power_loss_MW);
  }
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double reduction_kN = rows[0].max_thrust_kN - rows[i].max_thrust_kN;
    const double slope_kW_per_kN = rows[i].max_power_loss_MW * 1e3 / reduction_kN;
    EXPECT_GE(slope_kW_per_kN, 4.0) << rows[i].thrust_ref_kN << " kN";
    EXPECT_LE(slope_kW_per_kN, 9.0) << rows[i].thrust_ref_kN << " kN";
    EXPECT_LT(rows[i].max_thrust_kN, rows[i].thrust_ref_kN * 1.05);
  }
  // Incremental slope between the first and the last limit, the paper's "about 6 kW per kN".
  const double d_loss = rows[4].max_power_loss_MW - rows[1].max_power_loss_MW;
  const double d_thrust = rows[1].max_thrust_kN - rows[4].max_thrust_kN;
  EXPECT_GE(d_loss * 1e3 / d_thrust, 4.0);
  EXPECT_LE(d_loss * 1e3 / d_thrust, 9.0);
  EXPECT_TRUE(std::filesystem::exists(dir / "table2.csv"));
  std::filesystem::remove_all(dir);
}
