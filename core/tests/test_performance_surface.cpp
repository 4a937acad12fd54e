// PerformanceSurface: exact at the nodes, C1 across cell edges, gradient consistent with the
// value, no overshoot along grid lines, clamped outside the table, and the Cp optimum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/performance/performance_surface.h"
#include "core/performance/performance_table.h"

namespace farm::core {
namespace {

namespace fs = std::filesystem;

PerformanceTable rosco(const std::string& turbine) {
  return read_rosco_performance(fs::path(FARM_SOURCE_DIR) / "tests" / "data" / "rosco" /
                                ("Cp_Ct_Cq." + turbine + ".txt"));
}

const PerformanceSurface& dtu() {
  static const PerformanceSurface surface(rosco("DTU10MW"));
  return surface;
}

// The three coefficients, so each property is checked on all of them.
struct Coefficient {
  const char* name;
  SurfaceSample (PerformanceSurface::*sample)(double, double) const;
  double (PerformanceSurface::*value)(double, double) const;
  Eigen::MatrixXd PerformanceTable::*data;
};
const Coefficient kSampled[] = {
    {"cp", &PerformanceSurface::cp_sample, &PerformanceSurface::cp, &PerformanceTable::cp},
    {"ct", &PerformanceSurface::ct_sample, &PerformanceSurface::ct, &PerformanceTable::ct},
    {"cq", &PerformanceSurface::cq_sample, &PerformanceSurface::cq, &PerformanceTable::cq}};

TEST(PerformanceSurface, ExactAtEveryNodeOfTheRealTables) {
  for (const char* turbine : {"DTU10MW", "NREL5MW", "IEA15MW"}) {
    SCOPED_TRACE(turbine);
    const PerformanceSurface s(rosco(turbine));
    const PerformanceTable& t = s.table();
    for (std::size_t i = 0; i < t.tsr.size(); ++i) {
      for (std::size_t j = 0; j < t.pitch_rad.size(); ++j) {
        const auto r = static_cast<Eigen::Index>(i);
        const auto c = static_cast<Eigen::Index>(j);
        const double p = t.pitch_rad[j];
        const double l = t.tsr[i];
        ASSERT_EQ(s.cp(p, l), t.cp(r, c)) << "node tsr " << i << ", pitch " << j;
        ASSERT_EQ(s.ct(p, l), t.ct(r, c)) << "node tsr " << i << ", pitch " << j;
        ASSERT_EQ(s.cq(p, l), t.cq(r, c)) << "node tsr " << i << ", pitch " << j;
        const SurfaceSample cp = s.cp_sample(p, l);
        ASSERT_EQ(cp.value, t.cp(r, c));
        ASSERT_TRUE(cp.inside);
        ASSERT_EQ(s.ct_sample(p, l).value, t.ct(r, c));
      }
    }
  }
}

// Bicubic Hermite with PCHIP slopes reproduces any bilinear function exactly, on any grid: a
// check of the cell algebra, the cell lookup (O(1) and binary search) and the top-edge cells.
TEST(PerformanceSurface, ReproducesBilinearFunctionsOnUniformAndNonUniformGrids) {
  const auto f = [](double p, double l) { return 0.3 + 0.2 * p - 0.05 * l + 0.7 * p * l; };
  const std::vector<std::vector<double>> pitch_grids = {{0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3},
                                                        {-0.1, -0.05, 0.02, 0.1, 0.25, 0.4}};
  const std::vector<std::vector<double>> tsr_grids = {{2, 3, 4, 5, 6, 7, 8, 9, 10},
                                                      {1.5, 2, 3.5, 4, 7, 12}};
  for (std::size_t g = 0; g < pitch_grids.size(); ++g) {
    SCOPED_TRACE(g == 0 ? "uniform" : "non-uniform");
    PerformanceTable t;
    t.pitch_rad = pitch_grids[g];
    t.tsr = tsr_grids[g];
    const auto nt = static_cast<Eigen::Index>(t.tsr.size());
    const auto np = static_cast<Eigen::Index>(t.pitch_rad.size());
    t.cp.resize(nt, np);
    for (Eigen::Index i = 0; i < nt; ++i) {
      for (Eigen::Index j = 0; j < np; ++j) {
        t.cp(i, j) =
            f(t.pitch_rad[static_cast<std::size_t>(j)], t.tsr[static_cast<std::size_t>(i)]);
      }
    }
    t.ct = t.cp;
    t.cq = t.cp;
    const PerformanceSurface s(t);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> pitch(s.pitch_min_rad(), s.pitch_max_rad());
    std::uniform_real_distribution<double> tsr(s.tsr_min(), s.tsr_max());
    std::vector<std::pair<double, double>> points = {{s.pitch_max_rad(), s.tsr_max()},
                                                     {s.pitch_min_rad(), s.tsr_max()},
                                                     {s.pitch_max_rad(), s.tsr_min()}};
    for (int k = 0; k < 2000; ++k) points.emplace_back(pitch(rng), tsr(rng));
    for (const auto& [p, l] : points) {
      const SurfaceSample v = s.cp_sample(p, l);
      ASSERT_NEAR(v.value, f(p, l), 1e-13) << "at " << p << ", " << l;
      ASSERT_NEAR(v.d_dpitch_per_rad, 0.2 + 0.7 * l, 1e-11) << "at " << p << ", " << l;
      ASSERT_NEAR(v.d_dtsr, -0.05 + 0.7 * p, 1e-11) << "at " << p << ", " << l;
      ASSERT_TRUE(v.inside);
    }
  }
}

// C1: value and gradient agree on both sides of every interior cell edge, along both axes.
TEST(PerformanceSurface, ValueAndGradientContinuousAcrossCellEdges) {
  const PerformanceSurface& s = dtu();
  const PerformanceTable& t = s.table();
  constexpr double kEps = 1e-9;
  for (const Coefficient& c : kSampled) {
    SCOPED_TRACE(c.name);
    // Edges at a pitch node, crossed at TSR values on nodes and between them.
    for (std::size_t j = 1; j + 1 < t.pitch_rad.size(); ++j) {
      for (std::size_t i = 0; i + 1 < t.tsr.size(); i += 3) {
        for (double l : {t.tsr[i], 0.3 * t.tsr[i] + 0.7 * t.tsr[i + 1]}) {
          const SurfaceSample a = (s.*c.sample)(t.pitch_rad[j] - kEps, l);
          const SurfaceSample b = (s.*c.sample)(t.pitch_rad[j] + kEps, l);
          const double scale = 1.0 + std::abs(a.d_dpitch_per_rad) + std::abs(a.d_dtsr);
          ASSERT_NEAR(a.value, b.value, 4 * kEps * scale) << "pitch edge " << j << ", tsr " << l;
          ASSERT_NEAR(a.d_dpitch_per_rad, b.d_dpitch_per_rad, 1e-5 * scale)
              << "pitch edge " << j << ", tsr " << l;
          ASSERT_NEAR(a.d_dtsr, b.d_dtsr, 1e-5 * scale) << "pitch edge " << j << ", tsr " << l;
        }
      }
    }
    // Edges at a TSR node, crossed at pitch values on nodes and between them.
    for (std::size_t i = 1; i + 1 < t.tsr.size(); ++i) {
      for (std::size_t j = 0; j + 1 < t.pitch_rad.size(); j += 5) {
        for (double p : {t.pitch_rad[j], 0.6 * t.pitch_rad[j] + 0.4 * t.pitch_rad[j + 1]}) {
          const SurfaceSample a = (s.*c.sample)(p, t.tsr[i] - kEps);
          const SurfaceSample b = (s.*c.sample)(p, t.tsr[i] + kEps);
          const double scale = 1.0 + std::abs(a.d_dpitch_per_rad) + std::abs(a.d_dtsr);
          ASSERT_NEAR(a.value, b.value, 4 * kEps * scale) << "tsr edge " << i << ", pitch " << p;
          ASSERT_NEAR(a.d_dpitch_per_rad, b.d_dpitch_per_rad, 1e-5 * scale)
              << "tsr edge " << i << ", pitch " << p;
          ASSERT_NEAR(a.d_dtsr, b.d_dtsr, 1e-5 * scale) << "tsr edge " << i << ", pitch " << p;
        }
      }
    }
  }
}

TEST(PerformanceSurface, GradientMatchesCentralDifferenceInsideCells) {
  const PerformanceSurface& s = dtu();
  const PerformanceTable& t = s.table();
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<std::size_t> pick_pitch(0, t.pitch_rad.size() - 2);
  std::uniform_int_distribution<std::size_t> pick_tsr(0, t.tsr.size() - 2);
  std::uniform_real_distribution<double> frac(0.1, 0.9);
  for (const Coefficient& c : kSampled) {
    SCOPED_TRACE(c.name);
    for (int k = 0; k < 3000; ++k) {
      const std::size_t j = pick_pitch(rng);
      const std::size_t i = pick_tsr(rng);
      const double hp = t.pitch_rad[j + 1] - t.pitch_rad[j];
      const double ht = t.tsr[i + 1] - t.tsr[i];
      const double p = t.pitch_rad[j] + frac(rng) * hp;
      const double l = t.tsr[i] + frac(rng) * ht;
      const double dp = 1e-6 * hp;
      const double dl = 1e-6 * ht;
      const SurfaceSample g = (s.*c.sample)(p, l);
      const double fd_p =
          ((s.*c.sample)(p + dp, l).value - (s.*c.sample)(p - dp, l).value) / (2 * dp);
      const double fd_l =
          ((s.*c.sample)(p, l + dl).value - (s.*c.sample)(p, l - dl).value) / (2 * dl);
      ASSERT_NEAR(g.d_dpitch_per_rad, fd_p, 1e-5 * (1.0 + std::abs(fd_p))) << p << ", " << l;
      ASSERT_NEAR(g.d_dtsr, fd_l, 1e-5 * (1.0 + std::abs(fd_l))) << p << ", " << l;
      ASSERT_EQ(g.value, (s.*c.value)(p, l));  // the value-only path is the same polynomial
    }
  }
}

// PCHIP: along a grid line the interpolant stays between the two node values of each cell, so
// the surface never invents a Cp peak or a Ct dip that the table does not have.
TEST(PerformanceSurface, NoOvershootAlongGridLines) {
  const PerformanceSurface& s = dtu();
  const PerformanceTable& t = s.table();
  const auto within = [](double v, double a, double b) {
    return v >= std::min(a, b) - 1e-15 && v <= std::max(a, b) + 1e-15;
  };
  for (const Coefficient& c : kSampled) {
    SCOPED_TRACE(c.name);
    const Eigen::MatrixXd& m = t.*c.data;
    for (std::size_t i = 0; i < t.tsr.size(); ++i) {
      for (std::size_t j = 0; j + 1 < t.pitch_rad.size(); ++j) {
        const double a = m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
        const double b = m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j + 1));
        for (int q = 1; q < 10; ++q) {
          const double p = t.pitch_rad[j] + q / 10.0 * (t.pitch_rad[j + 1] - t.pitch_rad[j]);
          const double v = (s.*c.sample)(p, t.tsr[i]).value;
          ASSERT_TRUE(within(v, a, b))
              << v << " not in [" << a << ", " << b << "] at tsr row " << i << ", pitch cell " << j;
        }
      }
    }
    for (std::size_t j = 0; j < t.pitch_rad.size(); ++j) {
      for (std::size_t i = 0; i + 1 < t.tsr.size(); ++i) {
        const double a = m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
        const double b = m(static_cast<Eigen::Index>(i + 1), static_cast<Eigen::Index>(j));
        for (int q = 1; q < 10; ++q) {
          const double l = t.tsr[i] + q / 10.0 * (t.tsr[i + 1] - t.tsr[i]);
          const double v = (s.*c.sample)(t.pitch_rad[j], l).value;
          ASSERT_TRUE(within(v, a, b)) << v << " not in [" << a << ", " << b << "] at pitch "
                                       << "column " << j << ", tsr cell " << i;
        }
      }
    }
  }
}

TEST(PerformanceSurface, ClampsOutsideTheTableRange) {
  const PerformanceSurface& s = dtu();
  const double p_lo = s.pitch_min_rad();
  const double p_hi = s.pitch_max_rad();
  const double l_lo = s.tsr_min();
  const double l_hi = s.tsr_max();
  EXPECT_EQ(p_lo, pitch_deg_to_rad(-1.0));
  EXPECT_EQ(p_hi, pitch_deg_to_rad(24.75));
  EXPECT_EQ(l_lo, 3.0);
  EXPECT_EQ(l_hi, 14.75);
  const double p_mid = 0.1234;
  const double l_mid = 7.77;

  for (const Coefficient& c : kSampled) {
    SCOPED_TRACE(c.name);
    // Beyond a pitch edge: the edge value, zero pitch gradient, the edge's TSR gradient.
    for (const auto& [outside, edge] :
         {std::pair{p_lo - 0.05, p_lo}, std::pair{p_hi + 1.0, p_hi}}) {
      const SurfaceSample e = (s.*c.sample)(edge, l_mid);
      const SurfaceSample o = (s.*c.sample)(outside, l_mid);
      EXPECT_TRUE(e.inside);
      EXPECT_FALSE(o.inside);
      EXPECT_EQ(o.value, e.value);
      EXPECT_EQ(o.d_dpitch_per_rad, 0.0);
      EXPECT_EQ(o.d_dtsr, e.d_dtsr);
      EXPECT_NE(e.d_dtsr, 0.0);
    }
    // Beyond a TSR edge.
    for (const auto& [outside, edge] :
         {std::pair{l_lo - 2.5, l_lo}, std::pair{l_hi + 0.01, l_hi}}) {
      const SurfaceSample e = (s.*c.sample)(p_mid, edge);
      const SurfaceSample o = (s.*c.sample)(p_mid, outside);
      EXPECT_TRUE(e.inside);
      EXPECT_FALSE(o.inside);
      EXPECT_EQ(o.value, e.value);
      EXPECT_EQ(o.d_dtsr, 0.0);
      EXPECT_EQ(o.d_dpitch_per_rad, e.d_dpitch_per_rad);
      EXPECT_NE(e.d_dpitch_per_rad, 0.0);
    }
    // Beyond a corner: the corner node itself.
    const SurfaceSample corner = (s.*c.sample)(p_hi + 0.2, l_hi + 3.0);
    EXPECT_FALSE(corner.inside);
    EXPECT_EQ(corner.d_dpitch_per_rad, 0.0);
    EXPECT_EQ(corner.d_dtsr, 0.0);
  }
  EXPECT_EQ(s.cp(p_hi + 0.2, l_hi + 3.0), s.table().cp(47, 103));
  EXPECT_EQ(s.ct(-1e9, -1e9), s.table().ct(0, 0));
  EXPECT_EQ(s.cq(std::numeric_limits<double>::infinity(), 5.0), s.cq(p_hi, 5.0));

  EXPECT_TRUE(s.contains(p_lo, l_lo));
  EXPECT_TRUE(s.contains(p_hi, l_hi));
  EXPECT_FALSE(s.contains(std::nextafter(p_lo, -1.0), l_mid));
  EXPECT_FALSE(s.contains(p_mid, std::nextafter(l_hi, 100.0)));
  EXPECT_FALSE(s.contains(std::nan(""), l_mid));

  const SurfaceSample nan = s.cp_sample(std::nan(""), l_mid);
  EXPECT_TRUE(std::isnan(nan.value));
  EXPECT_TRUE(std::isnan(nan.d_dpitch_per_rad));
  EXPECT_FALSE(nan.inside);
  EXPECT_TRUE(std::isnan(s.ct(p_mid, std::nan(""))));
}

TEST(PerformanceSurface, CpMaxIsTheBestTableNode) {
  struct Expected {
    const char* turbine;
    double cp, pitch_deg, tsr;
  };
  for (const Expected& e :
       {Expected{"DTU10MW", 0.470403, 0.75, 8.0}, Expected{"NREL5MW", 0.465861, 0.0, 7.5},
        Expected{"IEA15MW", 0.47036, -1.0, 8.5}}) {
    SCOPED_TRACE(e.turbine);
    const PerformanceSurface s(rosco(e.turbine));
    const PerformanceSurface::Optimum best = s.cp_max();
    EXPECT_EQ(best.cp, e.cp);
    EXPECT_EQ(best.pitch_rad, pitch_deg_to_rad(e.pitch_deg));
    EXPECT_EQ(best.tsr, e.tsr);
    EXPECT_EQ(s.cp(best.pitch_rad, best.tsr), best.cp);
    EXPECT_EQ(s.table().cp.maxCoeff(), best.cp);
  }
}

// Dropping one pitch column makes the grid non-uniform (binary-search lookup). Cells whose
// slopes do not involve the dropped node must give the same numbers as the uniform-grid lookup.
TEST(PerformanceSurface, NonUniformLookupAgreesWithUniformLookup) {
  const PerformanceSurface& uniform = dtu();
  PerformanceTable t = uniform.table();
  constexpr Eigen::Index kDrop = 50;
  const auto drop = [&](Eigen::MatrixXd& m) {
    Eigen::MatrixXd out(m.rows(), m.cols() - 1);
    out << m.leftCols(kDrop), m.rightCols(m.cols() - kDrop - 1);
    m = out;
  };
  t.pitch_rad.erase(t.pitch_rad.begin() + kDrop);
  drop(t.cp);
  drop(t.ct);
  drop(t.cq);
  const PerformanceSurface sparse(t);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> frac(0.0, 1.0);
  for (int k = 0; k < 5000; ++k) {
    // Pitch cells [j, j+1] with j + 2 < kDrop (original indexing) are unaffected.
    const std::size_t j = static_cast<std::size_t>(frac(rng) * (kDrop - 3));
    const double p = t.pitch_rad[j] + frac(rng) * (t.pitch_rad[j + 1] - t.pitch_rad[j]);
    const double l = t.tsr.front() + frac(rng) * (t.tsr.back() - t.tsr.front());
    ASSERT_NEAR(sparse.cp(p, l), uniform.cp(p, l), 1e-15) << p << ", " << l;
    const SurfaceSample a = sparse.ct_sample(p, l);
    const SurfaceSample b = uniform.ct_sample(p, l);
    ASSERT_NEAR(a.d_dpitch_per_rad, b.d_dpitch_per_rad, 1e-12);
    ASSERT_NEAR(a.d_dtsr, b.d_dtsr, 1e-12);
  }
  // And the non-uniform surface is still exact at its nodes, including next to the gap.
  for (std::size_t j = 0; j < t.pitch_rad.size(); ++j) {
    ASSERT_EQ(sparse.cq(t.pitch_rad[j], t.tsr[20]), t.cq(20, static_cast<Eigen::Index>(j)));
  }
}

TEST(PerformanceSurface, RejectsAnInvalidTable) {
  PerformanceTable t = dtu().table();
  t.ct.resize(3, 3);
  EXPECT_THROW(PerformanceSurface{t}, std::invalid_argument);
}

}  // namespace
}  // namespace farm::core
