// Rotor grids (plant/wake/rotor_grid.h): FLORIS's turbine_grid and turbine_cubature_grid.
#include "plant/wake/rotor_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace farm::plant::wake {
namespace {

// (1/pi) times the integral of y^a z^b over the unit disc: for a and b even,
// 2 Gamma((a+1)/2) Gamma((b+1)/2) / ((a+b+2) Gamma((a+b+2)/2)) / pi; zero otherwise.
double disc_mean_of_monomial(int a, int b) {
  if (a % 2 != 0 || b % 2 != 0) return 0.0;
  const double integral = 2.0 * std::tgamma((a + 1) / 2.0) * std::tgamma((b + 1) / 2.0) /
                          ((a + b + 2) * std::tgamma((a + b + 2) / 2.0));
  return integral / std::numbers::pi;
}

double rule_of_monomial(const std::vector<RotorPoint>& pts, int a, int b) {
  double s = 0.0;
  for (const auto& p : pts) s += p.weight * std::pow(p.dy_m, a) * std::pow(p.dz_m, b);
  return s;
}

TEST(RotorGrid, CubatureWeightsSumToOneAndPointsLieOnTheDisc) {
  for (int n = 1; n <= kMaxCubaturePoints; ++n) {
    const auto pts = unit_disc_cubature(n);
    ASSERT_EQ(pts.size(), static_cast<std::size_t>(n * n)) << "N = " << n;
    double sum = 0.0;
    for (const auto& p : pts) {
      EXPECT_GT(p.weight, 0.0);
      EXPECT_LT(std::hypot(p.dy_m, p.dz_m), 1.0);
      sum += p.weight;
    }
    EXPECT_NEAR(sum, 1.0, 1e-15) << "N = " << n;
  }
}

TEST(RotorGrid, CubatureIntegratesPolynomialsOfDegreeBelowTwoNExactly) {
  for (int n = 1; n <= kMaxCubaturePoints; ++n) {
    const auto pts = unit_disc_cubature(n);
    for (int degree = 0; degree <= 2 * n - 1; ++degree) {
      for (int a = 0; a <= degree; ++a) {
        const int b = degree - a;
        EXPECT_NEAR(rule_of_monomial(pts, a, b), disc_mean_of_monomial(a, b), 1e-14)
            << "N = " << n << ", y^" << a << " z^" << b;
      }
    }
  }
}

TEST(RotorGrid, CubatureIsNotExactBeyondItsDegree) {
  // The rule's degree is sharp: the radial rule misses s^N, i.e. r^(2N) = (y^2 + z^2)^N.
  for (int n = 1; n <= kMaxCubaturePoints; ++n) {
    const auto pts = unit_disc_cubature(n);
    double rule = 0.0;
    for (const auto& p : pts) rule += p.weight * std::pow(p.dy_m * p.dy_m + p.dz_m * p.dz_m, n);
    const double exact = 1.0 / (n + 1.0);  // (1/pi) integral of r^(2N) r dr dtheta
    EXPECT_GT(std::abs(rule - exact), 1e-6) << "N = " << n;
  }
}

TEST(RotorGrid, CubatureReproducesFlorisTabulatedPoints) {
  // FLORIS v4.4 TurbineCubatureGrid.get_cubature_coefficients(4): r, t, q, A; y = r q, z = r t,
  // weight = A / N (A times B / pi with B = pi / N).
  const double r[4] = {-0.8880738339771152621607646, -0.4597008433809830609776340,
                       0.4597008433809830609776340, 0.8880738339771152621607646};
  const double t[4] = {-0.9238795325112867561281832, -0.3826834323650897717284600,
                       0.3826834323650897717284600, 0.9238795325112867561281832};
  const double q[4] = {0.3826834323650897717284600, 0.9238795325112867561281832,
                       0.9238795325112867561281832, 0.3826834323650897717284600};
  const auto pts = unit_disc_cubature(4);
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      const RotorPoint& p = pts[static_cast<std::size_t>(a * 4 + b)];
      EXPECT_NEAR(p.dy_m, r[a] * q[b], 1e-15);
      EXPECT_NEAR(p.dz_m, r[a] * t[b], 1e-15);
      EXPECT_NEAR(p.weight, 0.25 / 4.0, 1e-16);
    }
  }
  // N = 5: the centre node has A = 1/9 and the inner ring 0.2562429130942108069194067.
  const auto five = unit_disc_cubature(5);
  EXPECT_NEAR(five[12].weight * 5.0, 1.0 / 9.0, 1e-15);
  EXPECT_NEAR(five[5].weight * 5.0, 0.2562429130942108069194067, 1e-15);
  EXPECT_NEAR(std::hypot(five[5].dy_m, five[5].dz_m), 0.5958615826865180525340234, 1e-15);
}

TEST(RotorGrid, TurbineGridIsFlorisLinspaceOverHalfTheRadius) {
  const double d = 126.0;
  const auto pts = rotor_points(RotorGridType::kTurbineGrid, 3, d);
  ASSERT_EQ(pts.size(), 9u);
  const double l[3] = {-d / 4.0, 0.0, d / 4.0};
  for (int p = 0; p < 3; ++p) {
    for (int q = 0; q < 3; ++q) {
      EXPECT_DOUBLE_EQ(pts[static_cast<std::size_t>(p * 3 + q)].dy_m, l[p]);
      EXPECT_DOUBLE_EQ(pts[static_cast<std::size_t>(p * 3 + q)].dz_m, l[q]);
      EXPECT_DOUBLE_EQ(pts[static_cast<std::size_t>(p * 3 + q)].weight, 1.0 / 9.0);
    }
  }
  const auto hub = rotor_points(RotorGridType::kTurbineGrid, 1, d);
  ASSERT_EQ(hub.size(), 1u);
  EXPECT_EQ(hub[0].dy_m, 0.0);
  EXPECT_EQ(hub[0].dz_m, 0.0);
}

TEST(RotorGrid, ScalesWithTheDiameterAndRejectsBadSizes) {
  const auto unit = unit_disc_cubature(3);
  const auto big = rotor_points(RotorGridType::kCubature, 3, 200.0);
  for (std::size_t k = 0; k < unit.size(); ++k) {
    EXPECT_DOUBLE_EQ(big[k].dy_m, 100.0 * unit[k].dy_m);
    EXPECT_DOUBLE_EQ(big[k].dz_m, 100.0 * unit[k].dz_m);
  }
  EXPECT_THROW(unit_disc_cubature(0), std::invalid_argument);
  EXPECT_THROW(unit_disc_cubature(kMaxCubaturePoints + 1), std::invalid_argument);
  EXPECT_THROW(rotor_points(RotorGridType::kTurbineGrid, 0, 100.0), std::invalid_argument);
  EXPECT_EQ(parse_rotor_grid("turbine_cubature_grid"), RotorGridType::kCubature);
  EXPECT_THROW(parse_rotor_grid("flow_field_grid"), std::invalid_argument);
}

}  // namespace
}  // namespace farm::plant::wake
