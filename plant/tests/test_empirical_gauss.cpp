// The empirical Gaussian wake with wake-induced mixing (plant/wake/empirical_gauss_deficit.h)
// through WakeModel: physics invariants, steady and with delayed (dynamic) thrust coefficients.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "plant/wake/dynamic_wake_coupling.h"
#include "plant/wake/empirical_gauss_deficit.h"
#include "plant/wake/wake_model.h"

namespace farm::plant {
namespace {

constexpr double kD = 126.0;
constexpr double kHub = 90.0;

core::WakeSettings empirical(const std::string& grid = "turbine_grid", int n = 3) {
  core::WakeSettings s;
  s.velocity_model = "empirical_gauss";
  s.turbulence_model = "wake_induced_mixing";
  s.rotor_grid = grid;
  s.rotor_points = n;
  return s;
}

core::AmbientConditions ambient() {
  core::AmbientConditions a;
  a.wind_speed_m_s = 8.0;
  a.direction_deg = 270.0;
  a.turbulence_intensity = 0.06;
  return a;
}

std::vector<TurbinePlacement> row(int count, double spacing_d) {
  std::vector<TurbinePlacement> t;
  for (int k = 0; k < count; ++k) t.push_back({k * spacing_d * kD, 0.0, kD, kHub});
  return t;
}

// Rotor wind of a small probe (1 m rotor, hub point) at (x, y, z) behind one turbine of Ct 0.8.
double probe_wind(const core::WakeSettings& s, double x_m, double y_m, double z_m) {
  std::vector<TurbinePlacement> t{{0.0, 0.0, kD, kHub}, {x_m, y_m, 1.0, z_m}};
  core::WakeSettings one = s;
  one.rotor_points = 1;
  one.rotor_grid = "turbine_grid";
  Eigen::MatrixXd ct = Eigen::MatrixXd::Constant(2, 2, 0.8);
  ct(0, 1) = ct(1, 1) = 0.0001;
  return WakeModel(t, one).evaluate(ambient(), ct).rotor_wind_m_s[1];
}

TEST(EmpiricalGauss, SmoothedRampIsContinuousAndReachesTheNewRate) {
  const double l = 2.0;
  EXPECT_DOUBLE_EQ(wake::smoothed_ramp(-1.0, l), 0.0);
  EXPECT_NEAR(wake::smoothed_ramp(-1.0 + 1e-9, l), 0.0, 1e-12);
  EXPECT_NEAR(wake::smoothed_ramp(1.0 - 1e-9, l), 1.0, 1e-8);
  EXPECT_DOUBLE_EQ(wake::smoothed_ramp(3.0, l), 3.0);
  // Its slope (the expansion rate's share) runs from 0 to 1 smoothly: 1/2 at the breakpoint.
  const double h = 1e-6;
  EXPECT_NEAR((wake::smoothed_ramp(h, l) - wake::smoothed_ramp(-h, l)) / (2 * h), 0.5, 1e-6);
}

TEST(EmpiricalGauss, WidthFollowsTheExpansionRatesAndTheMixing) {
  const wake::EmpiricalGaussCoefficients c;
  const double s0 = c.sigma_0_d * kD;
  // Before the breakpoint (less the smoothing), the first rate; far after it, the second.
  EXPECT_NEAR(wake::empirical_width(c, 5 * kD, kD, s0, 0.0), s0 + 0.023 * 5 * kD, 1e-9);
  const double far = wake::empirical_width(c, 30 * kD, kD, s0, 0.0);
  EXPECT_NEAR(far, s0 + 0.023 * 10 * kD + 0.008 * 20 * kD, 1e-9);
  // Mixing M widens the wake by w_v M dx.
  EXPECT_NEAR(wake::empirical_width(c, 5 * kD, kD, s0, 0.01) -
                  wake::empirical_width(c, 5 * kD, kD, s0, 0.0),
              2.0 * 0.01 * 5 * kD, 1e-9);
}

TEST(EmpiricalGauss, DeficitVanishesFarAwayAndUpstream) {
  const core::WakeSettings s = empirical();
  const double u = ambient().wind_speed_m_s;
  // Upstream and just behind the rotor (within 0.1 m) there is no wake.
  EXPECT_EQ(probe_wind(s, -5 * kD, 0.0, kHub), u);
  EXPECT_EQ(probe_wind(s, 0.05, 0.0, kHub), u);
  // Far to the side: nil.
  EXPECT_NEAR(probe_wind(s, 6 * kD, 10 * kD, kHub), u, 1e-9);
  // Downstream, the deficit decays monotonically and fades far away.
  double last = probe_wind(s, 2 * kD, 0.0, kHub);
  EXPECT_LT(last, 0.8 * u);
  for (double x_d : {4.0, 8.0, 16.0, 32.0, 64.0, 128.0, 256.0, 1000.0}) {
    const double w = probe_wind(s, x_d * kD, 0.0, kHub);
    EXPECT_GT(w, last) << x_d << " D";
    last = w;
  }
  EXPECT_GT(last, 0.995 * u);
}

TEST(EmpiricalGauss, TiltDeflectsTheWakeUpward) {
  core::WakeSettings s = empirical();
  s.rotor_tilt_deg = {5.0, 0.0};
  const double above = probe_wind(s, 6 * kD, 0.0, kHub + 20.0);
  const double below = probe_wind(s, 6 * kD, 0.0, kHub - 20.0);
  EXPECT_LT(above, below);  // the wake centre rose: more deficit above the hub
  // Without tilt only the ground mirror breaks the symmetry, and it adds deficit below.
  s.rotor_tilt_deg = {0.0, 0.0};
  EXPECT_GT(probe_wind(s, 6 * kD, 0.0, kHub + 20.0), probe_wind(s, 6 * kD, 0.0, kHub - 20.0));
}

TEST(EmpiricalGauss, MixingIsTheNormOfOverlapTimesInductionOverDistanceSquared) {
  const WakeModel m(row(3, 6.0), empirical());
  const auto sol = m.evaluate_steady(ambient(), [](int, double) { return 0.8; });
  const double a = 0.5 * (1.0 - std::sqrt(1.0 - 0.8));
  EXPECT_EQ(sol.wake_induced_mixing[0], 0.0);  // atmospheric_ti_gain 0, nothing upstream
  // Turbine 2 lies fully in turbine 1's wake at 6 D: M = a / 6^2.
  EXPECT_NEAR(sol.wake_induced_mixing[1], a / 36.0, 1e-12);
  EXPECT_NEAR(sol.wake_induced_mixing[2], std::hypot(a / 36.0, a / 144.0), 1e-12);
  // The turbines' TI stays the ambient TI in this model.
  for (double ti : sol.turbulence_intensity) EXPECT_EQ(ti, 0.06);
}

TEST(EmpiricalGauss, MixingRaisesTheRecoveryOfDeepRows) {
  core::WakeSettings with = empirical();
  core::WakeSettings without = empirical();
  without.emg_mixing_gain_velocity = 0.0;
  const auto ct = [](int, double) { return 0.8; };
  const auto a = WakeModel(row(6, 6.0), with).evaluate_steady(ambient(), ct);
  const auto b = WakeModel(row(6, 6.0), without).evaluate_steady(ambient(), ct);
  EXPECT_EQ(a.rotor_wind_m_s[1], b.rotor_wind_m_s[1]);  // turbine 1 has no mixing to give
  for (int k = 2; k < 6; ++k) EXPECT_GT(a.rotor_wind_m_s[k], b.rotor_wind_m_s[k]) << k;
  // An atmospheric share of mixing widens every wake, the first one too.
  core::WakeSettings atmospheric = empirical();
  atmospheric.wim_atmospheric_ti_gain = 0.1;
  const auto c = WakeModel(row(6, 6.0), atmospheric).evaluate_steady(ambient(), ct);
  EXPECT_NEAR(c.wake_induced_mixing[0], 0.1 * 0.06, 1e-15);
  EXPECT_GT(c.rotor_wind_m_s[1], a.rotor_wind_m_s[1]);
}

TEST(EmpiricalGauss, DeratingUpstreamRaisesTheWindDownstream) {
  for (const char* grid : {"turbine_grid", "turbine_cubature_grid"}) {
    const WakeModel m(row(4, 6.0), empirical(grid, grid[8] == 'c' ? 4 : 3));
    Eigen::MatrixXd ct = Eigen::MatrixXd::Constant(4, 4, 0.8);
    const auto base = m.evaluate(ambient(), ct);
    ct(3, 0) = 0.5;  // turbine 4 sees turbine 1 derated (a delayed Ct)
    const auto derated = m.evaluate(ambient(), ct);
    EXPECT_GT(derated.rotor_wind_m_s[3], base.rotor_wind_m_s[3]) << grid;
    EXPECT_LT(derated.wake_induced_mixing[3], base.wake_induced_mixing[3]) << grid;
    EXPECT_EQ(derated.rotor_wind_m_s[1], base.rotor_wind_m_s[1]) << grid;
  }
}

TEST(EmpiricalGauss, DelayedFilteredCtReachesTheMixingAfterTheAdvectionTime) {
  // Row of 3 at 6 D, 8 m/s; turbine 1 derated to Ct 0.4 from t = 0. Its Ct reaches turbine 2
  // after 6 D / 8 m/s = 94.5 s and turbine 3 after 189 s.
  DynamicWakeSettings d;
  d.wake_step_s = 1.0;
  d.ct_filter_time_constant_s = 1.0;
  DynamicWakeCoupling coupling(WakeModel(row(3, 6.0), empirical()), d);
  coupling.initialise(0.0, {0.8, 0.8, 0.8});
  coupling.update(0.0, ambient());
  const double m3_before = coupling.last_solution().wake_induced_mixing[2];
  const double m2_before = coupling.last_solution().wake_induced_mixing[1];
  double t = 0.0;
  auto advance_to = [&](double t_end) {
    while (t < t_end - 1e-9) {
      for (int k = 0; k < 20; ++k) coupling.filter_ct(0, 0.4, 0.05);
      for (int k = 0; k < 20; ++k) coupling.filter_ct(1, 0.8, 0.05);
      for (int k = 0; k < 20; ++k) coupling.filter_ct(2, 0.8, 0.05);
      t += 1.0;
      coupling.update(t, ambient());
    }
  };
  advance_to(60.0);  // before turbine 2's delay, 6 D / 8 m/s = 94.5 s
  EXPECT_EQ(coupling.last_solution().wake_induced_mixing[1], m2_before);
  advance_to(120.0);  // turbine 2 sees the derate, turbine 3 not yet
  EXPECT_LT(coupling.last_solution().wake_induced_mixing[1], m2_before);
  advance_to(180.0);
  EXPECT_EQ(coupling.last_solution().wake_induced_mixing[2], m3_before);
  advance_to(260.0);
  EXPECT_LT(coupling.last_solution().wake_induced_mixing[2], m3_before);
}

TEST(EmpiricalGauss, RejectsInconsistentSettings) {
  core::WakeSettings s = empirical();
  s.turbulence_model = "crespo_hernandez";
  EXPECT_THROW(WakeModel(row(2, 6.0), s), std::invalid_argument);
  s = empirical();
  s.emg_breakpoints_d = {5.0, 10.0};
  EXPECT_THROW(WakeModel(row(2, 6.0), s), std::invalid_argument);
  s = empirical("turbine_cubature_grid", 7);
  EXPECT_THROW(WakeModel(row(2, 6.0), s), std::invalid_argument);
  core::WakeSettings g;
  g.turbulence_model = "wake_induced_mixing";
  EXPECT_THROW(WakeModel(row(2, 6.0), g), std::invalid_argument);
}

TEST(RotorGridInWakeModel, UnwakedTurbineSeesTheFreeStreamOnEveryGrid) {
  for (const char* model : {"gauss", "jensen", "empirical_gauss"}) {
    for (int n = 1; n <= 6; ++n) {
      core::WakeSettings s;
      s.velocity_model = model;
      s.turbulence_model =
          std::string(model) == "empirical_gauss" ? "wake_induced_mixing" : "crespo_hernandez";
      s.rotor_grid = "turbine_cubature_grid";
      s.rotor_points = n;
      const WakeModel m(row(3, 6.0), s);
      core::AmbientConditions a = ambient();
      a.shear_exponent = 0.12;
      const auto sol = m.evaluate_steady(a, [](int, double) { return 0.8; });
      EXPECT_EQ(sol.rotor_wind_m_s[0], m.free_stream_rotor_wind_m_s(a, 0)) << model << " " << n;
      EXPECT_LT(sol.rotor_wind_m_s[1], sol.rotor_wind_m_s[0]) << model << " " << n;
    }
  }
}

}  // namespace
}  // namespace farm::plant
