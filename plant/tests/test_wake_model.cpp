// WakeModel: the FLORIS v4 "gauss" (GCH extras off) and "jensen" models of
// docs/wake_models.md, each property checked against the equations written out again
// in this file, plus a direct transcription of FLORIS's sequential solver (push form, per rotor
// point, no pruning) that the optimised pull form must reproduce.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "plant/wake/wake_model.h"

namespace farm::plant {
namespace {

using std::numbers::pi;

constexpr double kD = 178.3;    // DTU 10 MW rotor diameter
constexpr double kHub = 119.0;  // DTU 10 MW hub height

core::WakeSettings settings(const std::string& model = "gauss", int rotor_points = 3) {
  core::WakeSettings s;
  s.velocity_model = model;
  s.rotor_points = rotor_points;
  return s;
}

core::AmbientConditions ambient(double u_m_s = 8.0, double direction_deg = 270.0, double ti = 0.06,
                                double shear = 0.0) {
  core::AmbientConditions a;
  a.wind_speed_m_s = u_m_s;
  a.direction_deg = direction_deg;
  a.turbulence_intensity = ti;
  a.shear_exponent = shear;
  return a;
}

TurbinePlacement at(double x_m, double y_m, double d_m = kD, double hub_m = kHub) {
  return {x_m, y_m, d_m, hub_m};
}

Eigen::MatrixXd uniform_ct(int n, double ct) {
  return Eigen::MatrixXd::Constant(n, n, ct);
}

// A DTU-10MW-like thrust curve: constant below rated, falling as 1/U^2 above.
double dtu_like_ct(int, double u_m_s) {
  return u_m_s < 11.4 ? 0.8 : 0.8 * (11.4 / u_m_s) * (11.4 / u_m_s);
}

// ---- The equations of docs/wake_models.md, written out independently of the implementation ----

double induction(double ct) {
  return 0.5 * (1.0 - std::sqrt(1.0 - ct));
}

// Far-wake onset x0 - x_i (docs/wake_models.md, zero yaw).
double far_wake_onset(double ct, double ti, double d) {
  const double s = std::sqrt(1.0 - ct);
  return d * (1.0 + s) / (std::sqrt(2.0) * (4.0 * 0.58 * ti + 2.0 * 0.077 * (1.0 - s)));
}

// sigma_y = sigma_z at distance dx behind the rotor (near-wake blend or far-wake line).
double wake_width(double ct, double ti, double d, double dx) {
  const double s = std::sqrt(1.0 - ct);
  const double sigma0 = 0.5 * d * std::sqrt((ct / (2.0 * (1.0 - s))) / (1.0 + s));
  const double x0 = far_wake_onset(ct, ti, d);
  if (dx >= x0) return (0.38 * ti + 0.004) * (dx - x0) + sigma0;
  return (x0 - dx) / x0 * 0.501 * d * std::sqrt(ct / 2.0) + dx / x0 * sigma0;
}

double amplitude(double ct, double sigma, double d) {
  return 1.0 - std::sqrt(std::clamp(1.0 - ct / (8.0 * sigma * sigma / (d * d)), 0.0, 1.0));
}

double gauss_fraction(double ct, double ti, double d, double dx, double dy, double dz) {
  const double sigma = wake_width(ct, ti, d, dx);
  return amplitude(ct, sigma, d) * std::exp(-(dy * dy + dz * dz) / (2.0 * sigma * sigma));
}

double crespo(double ct, double ti0, double dx, double d) {
  return 0.5 * std::pow(induction(ct), 0.8) * std::pow(ti0, 0.1) * std::pow(dx / d, -0.32);
}

// FLORIS's sequential solver transcribed literally: every wake pushed onto every rotor point of
// the farm, upstream first, sosfs, Crespo-Hernandez with the area overlap. No pruning.
struct Reference {
  std::vector<double> u, ti;
};

Reference floris_sequential(const std::vector<TurbinePlacement>& t, const core::WakeSettings& ws,
                            const core::AmbientConditions& a, double (*ct_curve)(int, double)) {
  const int nt = static_cast<int>(t.size());
  const int n = ws.rotor_points;
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const auto& p : t) {
    xmin = std::min(xmin, p.x_m), xmax = std::max(xmax, p.x_m);
    ymin = std::min(ymin, p.y_m), ymax = std::max(ymax, p.y_m);
  }
  const double xc = (xmin + xmax) / 2, yc = (ymin + ymax) / 2;
  const double th = std::fmod(std::fmod(a.direction_deg - 270.0, 360.0) + 360.0, 360.0) * pi / 180;
  std::vector<double> x(nt), y(nt);
  for (int k = 0; k < nt; ++k) {
    x[k] = (t[k].x_m - xc) * std::cos(th) - (t[k].y_m - yc) * std::sin(th) + xc;
    y[k] = (t[k].x_m - xc) * std::sin(th) + (t[k].y_m - yc) * std::cos(th) + yc;
  }
  std::vector<int> order(nt);
  for (int k = 0; k < nt; ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](int p, int q) { return x[p] < x[q]; });
  const double zref = a.reference_height_m < 0 ? t[0].hub_height_m : a.reference_height_m;
  // Point (k, p, q): y offset p, z offset q.
  auto off = [&](int k, int p) {
    if (n == 1) return 0.0;
    return -t[k].rotor_diameter_m / 4 + p * (t[k].rotor_diameter_m / 2) / (n - 1);
  };
  auto idx = [&](int k, int p, int q) { return (k * n + p) * n + q; };
  std::vector<double> u0(nt * n * n), w(nt * n * n, 0.0), ti(nt, a.turbulence_intensity);
  for (int k = 0; k < nt; ++k)
    for (int p = 0; p < n; ++p)
      for (int q = 0; q < n; ++q)
        u0[idx(k, p, q)] =
            a.wind_speed_m_s * std::pow((t[k].hub_height_m + off(k, q)) / zref, a.shear_exponent);
  auto rotor = [&](int k) {
    double s = 0;
    for (int m = 0; m < n * n; ++m) s += std::pow(u0[k * n * n + m] - w[k * n * n + m], 3);
    return std::cbrt(s / (n * n));
  };
  const bool jensen = ws.velocity_model == "jensen";
  for (int i : order) {
    const double ct = std::clamp(ct_curve(i, rotor(i)), 0.0001, 0.9999);
    const double ai = induction(ct), d = t[i].rotor_diameter_m, r = d / 2;
    const double s = std::sqrt(1 - ct);
    const double x0 = x[i] + far_wake_onset(ct, ti[i], d);
    const double sigma0 = 0.5 * d * std::sqrt((ct / (2 * (1 - s))) / (1 + s));
    const double kw = 0.38 * ti[i] + 0.004;
    for (int k = 0; k < nt; ++k) {
      int overlap = 0;
      for (int p = 0; p < n; ++p)
        for (int q = 0; q < n; ++q) {
          const double px = x[k], py = y[k] + off(k, p), pz = t[k].hub_height_m + off(k, q);
          double def = 0;
          if (jensen) {
            const double dx = px - x[i];
            if (dx > 0.001 && std::hypot(py - y[i], pz - t[i].hub_height_m) < 0.05 * dx + r)
              def = 2 * ai * std::pow(r / (r + 0.05 * dx + 0.001), 2);
          } else {
            double sg = -1;
            if (px >= x0) {
              sg = kw * (px - x0) + sigma0;
            } else if (px > x[i] + 0.1) {
              sg = (x0 - px) / (x0 - x[i]) * 0.501 * d * std::sqrt(ct / 2) +
                   (px - x[i]) / (x0 - x[i]) * sigma0;
            }
            if (sg > 0) {
              const double rr = std::pow(py - y[i], 2) / (2 * sg * sg) +
                                std::pow(pz - t[i].hub_height_m, 2) / (2 * sg * sg);
              def = amplitude(ct, sg, d) * std::exp(-rr);
            }
          }
          const double wi = def * u0[idx(k, p, q)];
          w[idx(k, p, q)] = std::sqrt(w[idx(k, p, q)] * w[idx(k, p, q)] + wi * wi);
          overlap += wi > 0.05;
        }
      const double dx = x[k] - x[i];
      if (dx > 0.1 && x[k] > x[i] && std::abs(y[i] - y[k]) < 2 * d && dx <= 15 * d) {
        const double add =
            static_cast<double>(overlap) / (n * n) * crespo(ct, a.turbulence_intensity, dx, d);
        ti[k] = std::max(std::sqrt(add * add + std::pow(a.turbulence_intensity, 2)), ti[k]);
      }
    }
  }
  Reference out;
  for (int k = 0; k < nt; ++k) out.u.push_back(rotor(k));
  out.ti = ti;
  return out;
}

// Rotor wind at one probe (hub point, rotor_points = 1) behind a single source of given Ct.
double probe_deficit(double dx, double dy, double ct, const std::string& model = "gauss") {
  const WakeModel m({at(0, 0), at(dx, dy)}, settings(model, 1));
  const auto s = m.evaluate(ambient(), uniform_ct(2, ct));
  return 1.0 - s.rotor_wind_m_s[1] / 8.0;
}

// ---- Single Gaussian wake ----

TEST(WakeGauss, CentrelineDeficitDecaysWithDistanceBeyondNearWake) {
  const double x0 = far_wake_onset(0.8, 0.06, kD);
  ASSERT_LT(x0, 5.0 * kD);  // the probes below are all in the far wake
  double previous = 1.0;
  for (double xd = 5.0; xd <= 20.0; xd += 1.5) {
    const double d = probe_deficit(xd * kD, 0, 0.8);
    EXPECT_GT(d, 0.0) << xd;
    EXPECT_LT(d, previous) << "deficit must fall with distance, at x = " << xd << " D";
    previous = d;
  }
  EXPECT_LT(previous, 0.2);  // far wake recovers
}

TEST(WakeGauss, LateralProfileIsGaussianWithFarWakeWidth) {
  const double ct = 0.75, dx = 9.0 * kD;
  // Probes side by side at the same x do not wake each other (dx = 0).
  std::vector<TurbinePlacement> layout{at(0, 0)};
  const std::vector<double> offsets_d{0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.3};
  for (double y : offsets_d) layout.push_back(at(dx, y * kD));
  const WakeModel m(layout, settings("gauss", 1));
  const auto s = m.evaluate(ambient(), uniform_ct(static_cast<int>(layout.size()), ct));
  // Least-squares line ln(deficit) = c0 + c1 y^2.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double nn = static_cast<double>(offsets_d.size());
  std::vector<double> xs, ys;
  for (std::size_t k = 0; k < offsets_d.size(); ++k) {
    const double y = offsets_d[k] * kD;
    const double ln_d = std::log(1.0 - s.rotor_wind_m_s[k + 1] / 8.0);
    xs.push_back(y * y), ys.push_back(ln_d);
    sx += y * y, sy += ln_d, sxx += y * y * y * y, sxy += y * y * ln_d;
  }
  const double slope = (nn * sxy - sx * sy) / (nn * sxx - sx * sx);
  const double intercept = (sy - slope * sx) / nn;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    EXPECT_NEAR(ys[k], intercept + slope * xs[k], 1e-9) << "not linear in y^2 at " << k;
  }
  const double sigma = wake_width(ct, 0.06, kD, dx);
  ASSERT_GT(dx, far_wake_onset(ct, 0.06, kD));
  // Far wake: sigma_y = k_y (x - x0) + sigma_y0, k_y = 0.38 I + 0.004.
  EXPECT_NEAR(slope, -1.0 / (2.0 * sigma * sigma), 1e-9 / (sigma * sigma));
  EXPECT_NEAR(std::exp(intercept), amplitude(ct, sigma, kD), 1e-10);
}

TEST(WakeGauss, AmplitudeMatchesMomentumDeficitExpression) {
  for (double ct : {0.3, 0.6, 0.8, 0.95}) {
    for (double xd : {2.0, 3.5, 6.0, 10.0, 14.0}) {  // near-wake blend and far wake
      const double sigma = wake_width(ct, 0.06, kD, xd * kD);
      const double expected = 1.0 - std::sqrt(1.0 - ct / (8.0 * sigma * sigma / (kD * kD)));
      EXPECT_NEAR(probe_deficit(xd * kD, 0, ct), expected, 1e-12) << ct << " " << xd;
    }
  }
}

TEST(WakeGauss, NoDeficitUpstreamOrBesideTheRotor) {
  EXPECT_EQ(probe_deficit(-5 * kD, 0, 0.8), 0.0);
  EXPECT_EQ(probe_deficit(0.05, 2 * kD, 0.8), 0.0);  // within FLORIS's 0.1 m guard
}

// ---- Symmetry and invariance ----

std::vector<TurbinePlacement> staggered() {
  return {at(0, 0), at(6 * kD, 0.4 * kD), at(12 * kD, -0.3 * kD), at(6 * kD, 3 * kD),
          at(13 * kD, 2.5 * kD)};
}

void expect_same(const WakeSolution& a, const WakeSolution& b, double rel, const std::string& why) {
  ASSERT_EQ(a.rotor_wind_m_s.size(), b.rotor_wind_m_s.size());
  for (std::size_t k = 0; k < a.rotor_wind_m_s.size(); ++k) {
    EXPECT_NEAR(a.rotor_wind_m_s[k], b.rotor_wind_m_s[k], rel * std::abs(a.rotor_wind_m_s[k]))
        << why << ", turbine " << k;
    EXPECT_NEAR(a.turbulence_intensity[k], b.turbulence_intensity[k],
                rel * a.turbulence_intensity[k])
        << why << ", turbine " << k;
  }
}

TEST(WakeModelSymmetry, MirroredLayoutGivesSameWinds) {
  for (const std::string model : {"gauss", "jensen"}) {
    const auto base = staggered();
    auto mirror_y = base, mirror_x = base;
    for (auto& t : mirror_y) t.y_m = -t.y_m;
    for (auto& t : mirror_x) t.x_m = -t.x_m;
    const auto a = WakeModel(base, settings(model)).evaluate_steady(ambient(12.0), dtu_like_ct);
    const auto b = WakeModel(mirror_y, settings(model)).evaluate_steady(ambient(12.0), dtu_like_ct);
    const auto c =
        WakeModel(mirror_x, settings(model)).evaluate_steady(ambient(12.0, 90.0), dtu_like_ct);
    expect_same(a, b, 1e-12, model + " y -> -y");
    expect_same(a, c, 1e-12, model + " x -> -x, direction + 180");
    // The layout must actually be waked, or the symmetry says nothing.
    EXPECT_LT(a.rotor_wind_m_s[2], 0.9 * a.rotor_wind_m_s[0]) << model;
  }
}

TEST(WakeModelSymmetry, RotatingLayoutAndDirectionTogetherChangesNothing) {
  std::vector<TurbinePlacement> grid;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      grid.push_back(at(c * 5.0 * kD + 17.0 * r, r * 4.0 * kD - 23.0 * c));
  for (const std::string model : {"gauss", "jensen"}) {
    for (double wd : {270.0, 284.0}) {
      const auto amb = ambient(9.0, wd, 0.08, 0.12);
      const WakeModel m(grid, settings(model));
      const auto ref = m.evaluate_steady(amb, dtu_like_ct);
      for (double phi : {37.0, 123.0, 271.5}) {
        // Rotating the layout counter-clockwise by phi turns the wind's heading by phi too,
        // which is the meteorological direction minus phi.
        const double c = std::cos(phi * pi / 180), s = std::sin(phi * pi / 180);
        auto rotated = grid;
        for (auto& t : rotated) {
          const double x = t.x_m + 500.0, y = t.y_m - 300.0;  // about an arbitrary point
          t.x_m = x * c - y * s;
          t.y_m = x * s + y * c;
        }
        auto amb_r = amb;
        amb_r.direction_deg = wd - phi;
        const auto rot = WakeModel(rotated, settings(model)).evaluate_steady(amb_r, dtu_like_ct);
        expect_same(ref, rot, 1e-9, model + " phi = " + std::to_string(phi));
        EXPECT_EQ(ref.order, rot.order);
      }
    }
  }
}

TEST(WakeModelDirection, RowAlongXIsWakedFromWestNotFromNorth) {
  const WakeModel m({at(0, 0), at(7 * kD, 0), at(14 * kD, 0)}, settings());
  const auto west = m.evaluate_steady(ambient(8.0, 270.0), dtu_like_ct);
  EXPECT_EQ(west.order, (std::vector<int>{0, 1, 2}));
  EXPECT_LT(west.rotor_wind_m_s[1], 0.8 * west.rotor_wind_m_s[0]);
  EXPECT_LT(west.rotor_wind_m_s[2], 0.8 * west.rotor_wind_m_s[0]);
  const auto north = m.evaluate_steady(ambient(8.0, 0.0), dtu_like_ct);
  for (int k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(north.rotor_wind_m_s[k], 8.0) << k;
    EXPECT_DOUBLE_EQ(north.turbulence_intensity[k], 0.06) << k;
  }
  const auto east = m.evaluate_steady(ambient(8.0, 90.0), dtu_like_ct);
  EXPECT_EQ(east.order, (std::vector<int>{2, 1, 0}));
  EXPECT_NEAR(east.rotor_wind_m_s[2], 8.0, 1e-12);
  EXPECT_NEAR(east.rotor_wind_m_s[0], west.rotor_wind_m_s[2], 1e-12);
  // Wind frame: at 0 deg the streamwise axis is -y, so the row lies across the wind.
  EXPECT_NEAR(north.streamwise_m[0], north.streamwise_m[2], 1e-9);
  EXPECT_NEAR(north.spanwise_m[2] - north.spanwise_m[0], 14 * kD, 1e-9);
}

// ---- Superposition ----

TEST(WakeGauss, TwoWakesCombineAsSumOfSquaresOfFreeStreamDeficits) {
  // Two turbines side by side (they do not interact) and a hub-point probe behind them, with
  // shear, so "free-stream based" matters: each wake is scaled by u_init, not the waked speed.
  const auto amb = ambient(8.0, 270.0, 0.06, 0.12);
  const TurbinePlacement a = at(0, -0.5 * kD), b = at(0, 0.7 * kD), probe = at(7 * kD, 0);
  const auto s = settings("gauss", 1);
  const WakeModel only_a({a, probe}, s), only_b({b, probe}, s), both({a, b, probe}, s);
  const double u_free = only_a.free_stream_rotor_wind_m_s(amb, 1);
  const double da = u_free - only_a.evaluate(amb, uniform_ct(2, 0.8)).rotor_wind_m_s[1];
  const double db = u_free - only_b.evaluate(amb, uniform_ct(2, 0.8)).rotor_wind_m_s[1];
  const double dab = u_free - both.evaluate(amb, uniform_ct(3, 0.8)).rotor_wind_m_s[2];
  EXPECT_GT(da, 0.3);
  EXPECT_GT(db, 0.3);
  EXPECT_GT(dab, std::max(da, db) + 0.1);
  EXPECT_NEAR(dab, std::sqrt(da * da + db * db), 1e-12);
  EXPECT_LT(dab, da + db - 0.1);  // not linear superposition
}

// ---- Jensen ----

TEST(WakeJensen, InsideConeFormulaAndZeroOutside) {
  for (double ct : {0.5, 0.8}) {
    for (double xd : {2.0, 5.0, 10.0}) {
      const double dx = xd * kD, r = kD / 2, edge = 0.05 * dx + r;
      const double expected = 2.0 * induction(ct) * std::pow(r / (r + 0.05 * dx + 0.001), 2);
      EXPECT_NEAR(probe_deficit(dx, 0, ct, "jensen"), expected, 1e-14);
      EXPECT_NEAR(probe_deficit(dx, edge - 0.5, ct, "jensen"), expected, 1e-14);
      EXPECT_EQ(probe_deficit(dx, edge + 0.5, ct, "jensen"), 0.0);
      EXPECT_EQ(probe_deficit(dx, -(edge + 0.5), ct, "jensen"), 0.0);
    }
  }
  EXPECT_EQ(probe_deficit(-3 * kD, 0, 0.8, "jensen"), 0.0);
}

// ---- Crespo-Hernandez ----

TEST(WakeCrespo, DownstreamTurbineTurbulenceFollowsFormula) {
  const double ti0 = 0.06, ct = 0.8;
  for (double xd : {4.0, 7.0, 12.0}) {
    const WakeModel m({at(0, 0), at(xd * kD, 0)}, settings());
    const auto s = m.evaluate(ambient(8.0, 270.0, ti0), uniform_ct(2, ct));
    EXPECT_EQ(s.turbulence_intensity[0], ti0);
    const double add = crespo(ct, ti0, xd * kD, kD);  // all 9 points are deep in the wake
    EXPECT_GT(s.turbulence_intensity[1], ti0 + 0.01);
    EXPECT_NEAR(s.turbulence_intensity[1], std::sqrt(add * add + ti0 * ti0), 1e-14) << xd;
  }
  // Beyond 15 D no added turbulence reaches the turbine.
  const WakeModel far({at(0, 0), at(15.5 * kD, 0)}, settings());
  EXPECT_EQ(far.evaluate(ambient(), uniform_ct(2, ct)).turbulence_intensity[1], ti0);
}

TEST(WakeCrespo, PartialOverlapScalesAddedTurbulence) {
  // A turbine offset by 1 D at 7 D: only some rotor points see a deficit above 0.05 m/s.
  const double ti0 = 0.06, ct = 0.8, dx = 7 * kD, dy = 1.0 * kD;
  const WakeModel m({at(0, 0), at(dx, dy)}, settings());
  const auto s = m.evaluate(ambient(8.0, 270.0, ti0), uniform_ct(2, ct));
  int inside = 0;
  for (double oy : {-0.25, 0.0, 0.25})
    for (double oz : {-0.25, 0.0, 0.25})
      inside += gauss_fraction(ct, ti0, kD, dx, dy + oy * kD, oz * kD) * 8.0 > 0.05;
  ASSERT_GT(inside, 0);
  ASSERT_LT(inside, 9);
  const double add = inside / 9.0 * crespo(ct, ti0, dx, kD);
  EXPECT_NEAR(s.turbulence_intensity[1], std::sqrt(add * add + ti0 * ti0), 1e-14);
}

TEST(WakeCrespo, StrongestUpstreamContributionWins) {
  // The third turbine sees both upstream wakes; its TI is the larger single contribution.
  const double ti0 = 0.06;
  const WakeModel m({at(0, 0), at(5 * kD, 0), at(10 * kD, 0)}, settings("jensen"));
  const auto s = m.evaluate(ambient(8.0, 270.0, ti0), uniform_ct(3, 0.8));
  const double from_near = crespo(0.8, ti0, 5 * kD, kD);
  EXPECT_NEAR(s.turbulence_intensity[2], std::sqrt(from_near * from_near + ti0 * ti0), 1e-14);
}

// ---- Shear and the rotor average ----

TEST(WakeModelShear, RotorAverageMatchesFlorisReference) {
  // docs/wake_models.md: IEA 10 MW (D = 198 m, HH = 119 m), alpha = 0.12, no wake: 0.99524 U_hub.
  const WakeModel m({at(0, 0, 198.0, 119.0)}, settings());
  const auto amb = ambient(8.0, 270.0, 0.06, 0.12);
  const double u = m.free_stream_rotor_wind_m_s(amb, 0);
  EXPECT_NEAR(u, 7.9619, 5e-5);
  EXPECT_NEAR(u / 8.0, 0.99524, 5e-6);
  EXPECT_EQ(m.evaluate_steady(amb, dtu_like_ct).rotor_wind_m_s[0], u);
  // The hub point alone sees U exactly; the reference height is the first hub height.
  EXPECT_EQ(
      WakeModel({at(0, 0, 198.0, 119.0)}, settings("gauss", 1)).free_stream_rotor_wind_m_s(amb, 0),
      8.0);
}

// ---- The Ct matrix and the steady solver ----

TEST(WakeModelEvaluate, EachTurbineUsesItsOwnRowOfCtSeen) {
  const WakeModel m({at(0, 0), at(6 * kD, 0), at(12 * kD, 0)}, settings());
  const auto amb = ambient();
  const auto base = m.evaluate(amb, uniform_ct(3, 0.8));
  Eigen::MatrixXd ct = uniform_ct(3, 0.8);
  ct(2, 0) = 0.4;  // only turbine 2's view of turbine 0 changes
  const auto changed = m.evaluate(amb, ct);
  EXPECT_EQ(changed.rotor_wind_m_s[0], base.rotor_wind_m_s[0]);
  EXPECT_EQ(changed.rotor_wind_m_s[1], base.rotor_wind_m_s[1]);
  EXPECT_GT(changed.rotor_wind_m_s[2], base.rotor_wind_m_s[2] + 0.01);
  // Derating an upstream turbine (as its downstream neighbour sees it) raises the wind there.
  ct = uniform_ct(3, 0.8);
  ct(1, 0) = 0.5;
  EXPECT_GT(m.evaluate(amb, ct).rotor_wind_m_s[1], base.rotor_wind_m_s[1] + 0.2);
  // Ct is clipped to [0.0001, 0.9999].
  EXPECT_EQ(m.evaluate(amb, uniform_ct(3, 1.5)).rotor_wind_m_s,
            m.evaluate(amb, uniform_ct(3, 0.9999)).rotor_wind_m_s);
  EXPECT_EQ(m.evaluate(amb, uniform_ct(3, -1.0)).rotor_wind_m_s,
            m.evaluate(amb, uniform_ct(3, 0.0001)).rotor_wind_m_s);
}

TEST(WakeModelEvaluate, SteadyEqualsEvaluateWithTheSteadyCts) {
  std::vector<TurbinePlacement> grid;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) grid.push_back(at(c * 5.0 * kD, r * 5.0 * kD));
  const WakeModel m(grid, settings());
  const auto amb = ambient(12.0, 273.0, 0.06, 0.12);
  const auto steady = m.evaluate_steady(amb, dtu_like_ct);
  Eigen::MatrixXd ct(9, 9);
  for (int j = 0; j < 9; ++j) ct.col(j).setConstant(dtu_like_ct(j, steady.rotor_wind_m_s[j]));
  const auto ev = m.evaluate(amb, ct);
  EXPECT_EQ(ev.rotor_wind_m_s, steady.rotor_wind_m_s);
  EXPECT_EQ(ev.turbulence_intensity, steady.turbulence_intensity);
  // Both Ct branches are exercised: free-stream turbines above rated, waked ones below.
  EXPECT_GT(*std::max_element(steady.rotor_wind_m_s.begin(), steady.rotor_wind_m_s.end()), 11.4);
  EXPECT_LT(*std::min_element(steady.rotor_wind_m_s.begin(), steady.rotor_wind_m_s.end()), 11.4);
}

TEST(WakeModelReference, MatchesFlorisSequentialSolverTranscription) {
  std::vector<TurbinePlacement> grid;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      grid.push_back(at(c * 5.5 * kD + 31.0 * ((r * 3 + c) % 4), r * 4.5 * kD - 19.0 * c,
                        c == 2 ? 198.0 : kD, r == 1 ? 125.0 : kHub));
  for (const std::string model : {"gauss", "jensen"}) {
    for (int n : {1, 3, 4}) {
      for (double wd : {270.0, 281.0, 3.0, 137.5, 224.0}) {
        for (double u : {8.0, 12.0}) {
          const auto ws = settings(model, n);
          const auto amb = ambient(u, wd, 0.07, 0.12);
          const auto got = WakeModel(grid, ws).evaluate_steady(amb, dtu_like_ct);
          const auto want = floris_sequential(grid, ws, amb, dtu_like_ct);
          // The comparison means something only if some turbines are deep in wakes.
          if (wd == 270.0) {
            EXPECT_LT(*std::min_element(want.u.begin(), want.u.end()), 0.85 * u);
          }
          for (std::size_t k = 0; k < grid.size(); ++k) {
            EXPECT_NEAR(got.rotor_wind_m_s[k], want.u[k], 1e-11 * want.u[k])
                << model << " n=" << n << " wd=" << wd << " U=" << u << " turbine " << k;
            EXPECT_NEAR(got.turbulence_intensity[k], want.ti[k], 1e-12)
                << model << " n=" << n << " wd=" << wd << " U=" << u << " turbine " << k;
          }
        }
      }
    }
  }
}

TEST(WakeModelValidation, RejectsBadSettingsAndInputs) {
  EXPECT_THROW(WakeModel({at(0, 0)}, settings("curl")), std::invalid_argument);
  auto bad_combination = settings();
  bad_combination.combination_model = "linear";
  EXPECT_THROW(WakeModel({at(0, 0)}, bad_combination), std::invalid_argument);
  auto bad_turbulence = settings();
  bad_turbulence.turbulence_model = "frandsen";
  EXPECT_THROW(WakeModel({at(0, 0)}, bad_turbulence), std::invalid_argument);
  EXPECT_THROW(WakeModel({at(0, 0)}, settings("gauss", 0)), std::invalid_argument);
  EXPECT_THROW(WakeModel({at(0, 0, 0.0)}, settings()), std::invalid_argument);
  EXPECT_THROW(WakeModel({at(0, 0), at(1000, 0, -10.0)}, settings()), std::invalid_argument);
  const WakeModel m({at(0, 0), at(1000, 0)}, settings());
  EXPECT_THROW(m.evaluate(ambient(), uniform_ct(3, 0.8)), std::invalid_argument);
  EXPECT_THROW(m.free_stream_rotor_wind_m_s(ambient(), 2), std::out_of_range);
  EXPECT_NO_THROW(WakeModel({}, settings()).evaluate_steady(ambient(), dtu_like_ct));
}

}  // namespace
}  // namespace farm::plant
