// The farm plant in time: derating upstream lifts the turbines behind, after the advection delay.
#include <gtest/gtest.h>

#include <cmath>

#include "farmsim/lib/farm_simulation.h"
#include "farmsim/lib/steady_farm.h"
#include "paths.h"
#include "turbine_agent/control/controller_config.h"

using namespace farm;

namespace {
// The shipped DTU 10 MW controller tracks the thrust this fraction below its limit.
double shipped_thrust_margin() {
  const auto turbine = core::load_turbine_config(test::config("turbines/dtu10mw.yaml"));
  return control::load_controller_config(test::config("controllers/dtu10mw.yaml"), turbine)
      .thrust.thrust_margin;
}
// Mean of a column over [t0, t1].
double mean_over(const sim::TimeSeries& ts, const std::string& column, double t0, double t1) {
  const auto& t = ts.column("Time_s");
  const auto& v = ts.column(column);
  double s = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) s += v[i], ++n;
  return s / n;
}

// A row of `n` DTU 10 MW at 7 D in a temporary farm file, and a scenario around it.
std::filesystem::path row_scenario(const std::filesystem::path& dir, int n, double duration_s,
                                   const std::string& references) {
  std::string farm =
      "name: row\nturbine_library: " + test::config("turbines").string() + "\nturbines:\n";
  for (int i = 0; i < n; ++i)
    farm += "  - {type: dtu10mw, x_m: " + std::to_string(1248.8 * i) + ", y_m: 0}\n";
  farm += "ambient: {wind_speed_m_s: 9.0, direction_deg: 270, turbulence_intensity: 0.06}\n";
  farm += "wake: {velocity_model: gauss, rotor_points: 3}\n";
  test::write_file(dir / "farm.yaml", farm);
  const std::string scenario = "name: row_test\nfarm: farm.yaml\ncontroller: " +
                               test::config("controllers/dtu10mw.yaml").string() +
                               "\nduration_s: " + std::to_string(duration_s) +
                               "\ncontrol_step_s: 0.05\nseed: 1\n" + references;
  test::write_file(dir / "scenario.yaml", scenario);
  return dir / "scenario.yaml";
}
}  // namespace

TEST(FarmRow5DerateUpstream, TurbinesBehindGainFromEachDerating) {
  const auto s = sim::load_farm_scenario(test::config("scenarios/farm_row5_derate_upstream.yaml"));
  const auto r = sim::run_farm_scenario(s, sim::SeriesOutput::in_memory());
  auto behind = [&](double t0, double t1) {
    double p = 0;
    for (int i = 1; i < 5; ++i) p += mean_over(r.turbines[i], "GenPwr_kW", t0, t1);
    return p;
  };
  const double before = behind(250, 300);   // T1 greedy
  const double derated = behind(550, 600);  // T1 at 4 MW, its wake change arrived
  const double limited = behind(850, 900);  // T1 held at 450 kN
  EXPECT_GT(derated, before * 1.01);
  EXPECT_GT(limited, derated * 1.01);
  // T1 itself: at 4 MW, then at its thrust limit.
  EXPECT_NEAR(mean_over(r.turbines[0], "GenPwr_kW", 550, 600), 4000.0, 40.0);
  EXPECT_NEAR(mean_over(r.turbines[0], "RotThrust_kN", 850, 900) / 450.0,
              1.0 - shipped_thrust_margin(), 0.01);
  // The farm power is the sum of the turbines' powers.
  const auto& farm_kw = r.farm.column("FarmPwr_kW");
  double sum = 0;
  for (const auto& t : r.turbines) sum += t.column("GenPwr_kW")[100];
  EXPECT_NEAR(farm_kw[100], sum, 1e-6 * sum);
}

TEST(FarmAdvection, DownstreamWindChangesOnlyAfterTheAdvectionDelay) {
  const auto dir = test::temp_dir("advection");
  const auto file =
      row_scenario(dir, 2, 400.0,
                   "references:\n  turbines:\n    - id: 1\n      power_w: {type: steps, "
                   "initial: 10.0e6, times_s: [50], values: [3.0e6]}\n");
  const auto s = sim::load_farm_scenario(file);
  const auto r = sim::run_farm_scenario(s, sim::SeriesOutput::in_memory());
  const auto& t = r.turbines[1].column("Time_s");
  const auto& wind = r.turbines[1].column("Wind_m_s");
  const double delay_s = 1248.8 / 9.0;  // streamwise distance over U_c = U
  const double arrival_s = 50.0 + delay_s;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < arrival_s - 0.05) {
      ASSERT_NEAR(wind[i], wind[0], 1e-9 * wind[0]) << "t = " << t[i];
    }
  }
  // Within one wake step after the exact delay the wind has risen.
  const std::size_t k = static_cast<std::size_t>(std::lround((arrival_s + 1.0 + 0.05) / 0.05));
  EXPECT_GT(wind[k], wind[0]);
  // Settled: the steady wake model with T1's final Ct gives T2's wind.
  const double ct1 = mean_over(r.turbines[0], "RtAeroCt", 390, 400);
  plant::WakeModel wm({{0, 0, 178.4, 119.0}, {1248.8, 0, 178.4, 119.0}}, s.farm.wake);
  Eigen::MatrixXd ct(2, 2);
  ct << ct1, ct1, ct1, ct1;
  const auto sol = wm.evaluate(s.farm.ambient, ct);
  EXPECT_NEAR(wind.back() / sol.rotor_wind_m_s[1], 1.0, 0.002);
  EXPECT_GT(wind.back(), wind[0] + 0.3);  // a real lift, not noise
  std::filesystem::remove_all(dir);
}

TEST(FarmSteadyMode, ReproducesTheSettledPlant) {
  const auto dir = test::temp_dir("steady_vs_time");
  const auto file = row_scenario(dir, 3, 30.0, "");
  const auto s = sim::load_farm_scenario(file);
  const auto r = sim::run_farm_scenario(s, sim::SeriesOutput::in_memory());
  const auto rows =
      sim::evaluate_steady_farm(s.farm, {9.0}, {270.0}, 0.06, "", test::config("controllers"));
  ASSERT_EQ(rows.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(rows[i].wind_m_s / r.turbines[i].column("Wind_m_s").back(), 1.0, 0.01) << i;
    EXPECT_NEAR(rows[i].power_kW / r.turbines[i].column("GenPwr_kW").back(), 1.0, 0.01) << i;
  }
  EXPECT_LT(rows[1].power_kW, 0.7 * rows[0].power_kW);  // the row is waked
  std::filesystem::remove_all(dir);
}

TEST(FarmDeterminism, SameScenarioSameHash) {
  const auto dir = test::temp_dir("farm_hash");
  const auto file = row_scenario(
      dir, 3, 60.0, "wind:\n  speed_m_s: {type: turbulent, turbulence_intensity: 0.08}\n");
  const auto s = sim::load_farm_scenario(file);
  const auto a = sim::run_farm_scenario(s, sim::SeriesOutput::in_memory()).hash();
  const auto b =
      sim::run_farm_scenario(sim::load_farm_scenario(file), sim::SeriesOutput::in_memory()).hash();
  EXPECT_EQ(a, b);
  std::filesystem::remove_all(dir);
}

TEST(FarmControllerInProcess, RowTracksTheFarmDemand) {
  const auto s = sim::load_farm_scenario(test::config("scenarios/farm_row5_damaged_upstream.yaml"));
  ASSERT_TRUE(s.farm_controller.has_value());
  const auto r = sim::run_farm_scenario(s, sim::SeriesOutput::in_memory());
  const auto& farm = r.summary["farm"];
  const double demand_mean_MW = farm["demand_energy_MWh"].get<double>() /
                                ((s.duration_s - farm["metrics_from_s"].get<double>()) / 3600.0);
  EXPECT_LT(farm["power_rmse_MW"].get<double>(), 0.02 * demand_mean_MW);
  EXPECT_NEAR(farm["available_at_start_MW"].get<double>(), 14.64, 0.2);  // 5.25 + 4 waked
  ASSERT_FALSE(farm["pjm_score"].is_null());
  EXPECT_GT(farm["pjm_score"]["composite"].get<double>(), 0.75);
  // The demand is a share of what the farm could give: no turbine ends greedy.
  for (const auto& t : r.turbines) EXPECT_EQ(t.column("Greedy").back(), 0.0);
}

TEST(FarmModelMismatch, OneAgentsThrustBiasLeavesItsTurbineAtTheLimitOverTheBias) {
  // Both turbines of a row are held at 450 kN; T1's controller reads its thrust 3 % low
  // (controller_model, turbines: [1]). The paper's robustness result, in the farm: integral
  // action holds F_hat on the target, so T1's true thrust settles at target / 0.97, while T2,
  // whose controller shares the plant's description, settles on the target itself.
  const auto dir = test::temp_dir("farm_mismatch");
  const auto file = row_scenario(dir, 2, 200.0,
                                 "controller_model: {thrust_bias: 0.97, turbines: [1]}\n"
                                 "references:\n  default: {thrust_limit_n: 450.0e3}\n");
  const auto s = sim::load_farm_scenario(file);
  ASSERT_EQ(s.controllers.size(), 2u);
  EXPECT_DOUBLE_EQ(s.controllers[0].thrust.calibration, 0.97 * s.controllers[1].thrust.calibration);
  const auto r = sim::run_farm_scenario(s, sim::SeriesOutput::in_memory());
  const double target_kn = 450.0 * (1.0 - shipped_thrust_margin());
  EXPECT_NEAR(mean_over(r.turbines[0], "RotThrust_kN", 150, 200) / (target_kn / 0.97), 1.0, 0.003);
  EXPECT_NEAR(mean_over(r.turbines[1], "RotThrust_kN", 150, 200) / target_kn, 1.0, 0.003);
}

TEST(FarmModelMismatch, AnUnknownTurbineIdIsRefusedNamingTheKey) {
  const auto dir = test::temp_dir("farm_mismatch_bad");
  const auto file =
      row_scenario(dir, 2, 10.0, "controller_model: {air_density_kg_m3: 1.18, turbines: [3]}\n");
  try {
    sim::load_farm_scenario(file);
    FAIL() << "turbine 3 of a 2-turbine farm was accepted";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scenario.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("controller_model.turbines"), std::string::npos) << what;
    EXPECT_NE(what.find("got 3"), std::string::npos) << what;
  }
}
