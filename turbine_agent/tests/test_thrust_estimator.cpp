// ThrustEstimator (turbine_agent/control/thrust_estimator.h): the paper's
// F_hat = c 1/2 rho pi R^2 v_hat^2 Ct(R omega_r / v_hat, theta), on tables whose Ct the surface
// reproduces exactly (constant, and linear in TSR and pitch), so the formula is checked alone.
#include <gtest/gtest.h>

#include <memory>
#include <numbers>

#include "core/performance/performance_surface.h"
#include "turbine_agent/control/thrust_estimator.h"

namespace {

using farm::control::ThrustEstimator;
using farm::core::PerformanceSurface;
using farm::core::PerformanceTable;

// Ct = c0 + c_tsr tsr + c_pitch pitch on a 6 x 5 grid (the bicubic Hermite surface with PCHIP
// slopes is exact on data linear along each axis).
std::shared_ptr<const PerformanceSurface> linear_ct(double c0, double c_tsr, double c_pitch) {
  PerformanceTable t;
  t.pitch_rad = {0.0, 0.05, 0.1, 0.15, 0.2};
  t.tsr = {2.0, 4.0, 6.0, 8.0, 10.0, 12.0};
  const auto rows = static_cast<Eigen::Index>(t.tsr.size());
  const auto cols = static_cast<Eigen::Index>(t.pitch_rad.size());
  t.cp = Eigen::MatrixXd::Constant(rows, cols, 0.4);
  t.cq = Eigen::MatrixXd::Constant(rows, cols, 0.05);
  t.ct.resize(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j)
      t.ct(i, j) = c0 + c_tsr * t.tsr[static_cast<std::size_t>(i)] +
                   c_pitch * t.pitch_rad[static_cast<std::size_t>(j)];
  t.source = "test";
  return std::make_shared<const PerformanceSurface>(std::move(t));
}

double disc_force(double rho, double radius_m, double wind_m_s) {
  return 0.5 * rho * std::numbers::pi * radius_m * radius_m * wind_m_s * wind_m_s;
}

TEST(ThrustEstimator, IsTheDiscForceTimesCt) {
  const ThrustEstimator est({89.15, 1.225, 1.0, linear_ct(0.75, 0.0, 0.0)});
  for (double v : {4.0, 8.0, 11.4, 20.0})
    EXPECT_NEAR(est.thrust_n(v, 0.9, 0.05), 0.75 * disc_force(1.225, 89.15, v),
                1e-9 * disc_force(1.225, 89.15, v));
}

TEST(ThrustEstimator, EvaluatesCtAtTheTipSpeedRatioAndPitch) {
  const double radius = 63.0, rho = 1.2;
  const ThrustEstimator est({radius, rho, 1.0, linear_ct(0.1, 0.06, -1.5)});
  const double v = 9.0, omega = 1.0, pitch = 0.08;
  const double tsr = radius * omega / v;  // 7: inside the table
  const double expected = disc_force(rho, radius, v) * (0.1 + 0.06 * tsr - 1.5 * pitch);
  EXPECT_NEAR(est.thrust_n(v, omega, pitch), expected, 1e-9 * expected);
  // Halving the rotor speed halves the TSR, not the force.
  const double slower = disc_force(rho, radius, v) * (0.1 + 0.06 * tsr / 2 - 1.5 * pitch);
  EXPECT_NEAR(est.thrust_n(v, omega / 2, pitch), slower, 1e-9 * slower);
}

TEST(ThrustEstimator, ScalesWithTheCalibrationFactor) {
  const auto ct = linear_ct(0.1, 0.06, 0.0);
  const ThrustEstimator plain({63.0, 1.225, 1.0, ct});
  const ThrustEstimator calibrated({63.0, 1.225, 0.944, ct});
  EXPECT_DOUBLE_EQ(calibrated.thrust_n(10.0, 1.1, 0.0), 0.944 * plain.thrust_n(10.0, 1.1, 0.0));
}

TEST(ThrustEstimator, HoldsCtAtTheTableEdgeOutsideIt) {
  const double radius = 63.0, rho = 1.225;
  const ThrustEstimator est({radius, rho, 1.0, linear_ct(0.1, 0.06, 0.0)});
  // omega R / v = 21: beyond the last TSR (12), so Ct is the edge value at TSR 12.
  const double v = 3.0;
  const double edge = disc_force(rho, radius, v) * (0.1 + 0.06 * 12.0);
  EXPECT_NEAR(est.thrust_n(v, 1.0, 0.0), edge, 1e-9 * edge);
}

}  // namespace
