// Farm turbulence: reproducibility, per-turbine statistics, advection lag along the wind, lateral
// coherence against the IEC model, the single-turbine limit and the wind-frame rotation. The
// references (Kaimal spectrum, IEC coherence, DFT) are evaluated here with libm.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "plant/inflow/farm_turbulence.h"
#include "plant/inflow/kaimal_turbulence.h"

namespace farm::plant {
namespace {

using std::numbers::pi;

constexpr double kU = 11.0;
constexpr double kTi = 0.1;
constexpr double kDiameter = 178.3;  // DTU 10 MW
constexpr double kRadius = 89.2;

FarmTurbulenceParameters farm(std::vector<double> x, std::vector<double> y, double radius,
                              double direction_deg, double duration_s, double dt_s,
                              std::uint64_t seed) {
  FarmTurbulenceParameters p;
  p.mean_wind_m_s = kU;
  p.turbulence_intensity = kTi;
  p.direction_deg = direction_deg;
  p.rotor_radius_m.assign(x.size(), radius);
  p.x_m = std::move(x);
  p.y_m = std::move(y);
  p.duration_s = duration_s;
  p.dt_s = dt_s;
  p.seed = seed;
  return p;
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double stdev(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size()));
}

// Pearson correlation of a[t] and b[t + lag] over the samples where both exist.
double correlation(const std::vector<double>& a, const std::vector<double>& b, long lag = 0) {
  const long n = static_cast<long>(std::min(a.size(), b.size()));
  const long begin = std::max(0L, -lag), end = std::min(n, n - lag);
  double ma = 0.0, mb = 0.0;
  for (long t = begin; t < end; ++t) {
    ma += a[t];
    mb += b[t + lag];
  }
  ma /= static_cast<double>(end - begin);
  mb /= static_cast<double>(end - begin);
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (long t = begin; t < end; ++t) {
    sab += (a[t] - ma) * (b[t + lag] - mb);
    saa += (a[t] - ma) * (a[t] - ma);
    sbb += (b[t + lag] - mb) * (b[t + lag] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

// The lag (in samples) in [-max_lag, max_lag] where corr(a[t], b[t + lag]) peaks.
long peak_lag(const std::vector<double>& a, const std::vector<double>& b, long max_lag,
              double* peak = nullptr) {
  long best = 0;
  double best_c = -2.0;
  for (long lag = -max_lag; lag <= max_lag; ++lag) {
    const double c = correlation(a, b, lag);
    if (c > best_c) {
      best_c = c;
      best = lag;
    }
  }
  if (peak) *peak = best_c;
  return best;
}

bool bit_identical(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  }
  return true;
}

double kaimal_reference(double f_hz) {
  const double sigma = kTi * kU, lu = 340.2 / kU;
  return 4.0 * sigma * sigma * lu / std::pow(1.0 + 6.0 * f_hz * lu, 5.0 / 3.0);
}

double iec_coherence(double d_m, double f_hz) {
  return std::exp(-12.0 * d_m * std::hypot(f_hz / kU, 0.12 / 340.2));
}

// DFT bins j = 1..bins of the record, X_j = sum_k u_k e^{-2 pi i j k / n}, by rotating a phasor
// (libm cos/sin once per bin; the recurrence's rounding drift is ~1e-12 over 8192 samples).
void dft_bins(const std::vector<double>& u, std::size_t bins, std::vector<double>& re,
              std::vector<double>& im) {
  const std::size_t n = u.size();
  re.assign(bins, 0.0);
  im.assign(bins, 0.0);
  for (std::size_t j = 1; j <= bins; ++j) {
    const double step = -2.0 * pi * static_cast<double>(j) / static_cast<double>(n);
    const double wr = std::cos(step), wi = std::sin(step);
    double cr = 1.0, ci = 0.0, sr = 0.0, si = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      sr += u[k] * cr;
      si += u[k] * ci;
      const double t = cr * wr - ci * wi;
      ci = cr * wi + ci * wr;
      cr = t;
    }
    re[j - 1] = sr;
    im[j - 1] = si;
  }
}

TEST(FarmTurbulenceTest, SameSeedGivesBitIdenticalSeries) {
  // A skewed 3 x 2 layout, mixed radii, a direction that is no multiple of 90 deg.
  FarmTurbulenceParameters p = farm({0, 900, 1800, 100, 1000, 1900}, {0, 50, 100, 900, 950, 1000},
                                    kRadius, 250.0, 600.0, 0.5, 7);
  p.rotor_radius_m = {89.2, 89.2, 60.0, 0.0, 89.2, 120.0};
  const auto a = farm_turbulence_series(p);
  const auto b = farm_turbulence_series(p);
  ASSERT_EQ(a.size(), 6u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].size(), 1201u);
    EXPECT_TRUE(bit_identical(a[i], b[i])) << "turbine " << i;
  }
  // The signals read back the samples, bit for bit.
  const auto signals = make_farm_turbulence(p);
  ASSERT_EQ(signals.size(), a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t k = 0; k < a[i].size(); k += 37) {
      ASSERT_EQ(signals[i]->at(static_cast<double>(k) * 0.5), a[i][k]) << i << " " << k;
    }
    EXPECT_DOUBLE_EQ(signals[i]->at(10.25), 0.5 * (a[i][20] + a[i][21]));
    EXPECT_EQ(signals[i]->at(-5.0), a[i].front());
    EXPECT_EQ(signals[i]->at(1e5), a[i].back());
  }
}

TEST(FarmTurbulenceTest, OtherSeedGivesOtherSeries) {
  FarmTurbulenceParameters p =
      farm({0, 7 * kDiameter, 0}, {0, 0, 3 * kDiameter}, kRadius, 270.0, 600.0, 0.5, 7);
  const auto a = farm_turbulence_series(p);
  p.seed = 8;
  const auto b = farm_turbulence_series(p);
  for (std::size_t i = 0; i < a.size(); ++i) {
    std::size_t differ = 0;
    double max_diff = 0.0;
    for (std::size_t k = 0; k < a[i].size(); ++k) {
      differ += a[i][k] != b[i][k];
      max_diff = std::max(max_diff, std::abs(a[i][k] - b[i][k]));
    }
    EXPECT_GT(differ, a[i].size() * 99 / 100) << "turbine " << i;
    EXPECT_GT(max_diff, 0.3) << "turbine " << i;
    EXPECT_LT(std::abs(correlation(a[i], b[i])), 0.5) << "turbine " << i;
  }
}

TEST(FarmTurbulenceTest, PointStdMatchesTurbulenceIntensityAtEveryTurbine) {
  // 3 x 3 turbines 5 D apart (3 lines of 3), point series, one hour at 2 Hz, two seeds.
  std::vector<double> x, y;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      x.push_back(5 * kDiameter * c);
      y.push_back(5 * kDiameter * r);
    }
  }
  double worst = 0.0, sum = 0.0;
  int count = 0;
  for (const std::uint64_t seed : {1u, 2u}) {
    const auto u = farm_turbulence_series(farm(x, y, 0.0, 270.0, 3600.0, 0.5, seed));
    ASSERT_EQ(u.size(), 9u);
    for (std::size_t i = 0; i < u.size(); ++i) {
      const double ratio = stdev(u[i]) / (kTi * kU);
      EXPECT_NEAR(ratio, 1.0, 0.1) << "seed " << seed << ", turbine " << i;
      EXPECT_NEAR(mean(u[i]), kU, 0.1) << "seed " << seed << ", turbine " << i;
      worst = std::max(worst, std::abs(ratio - 1.0));
      sum += ratio;
      ++count;
    }
  }
  std::cout << "[ std / (TI U) of 9 point series x 2 seeds, 1 h at 2 Hz: mean " << sum / count
            << ", worst |ratio - 1| " << worst << " ]\n";
  EXPECT_NEAR(sum / count, 1.0, 0.05);
}

TEST(FarmTurbulenceTest, TurbinesAlongTheWindSeeTheSameEddiesAnAdvectionTimeLater) {
  const double dt = 0.5, spacing = 7 * kDiameter;
  const double expected_lag = spacing / kU / dt;  // 226.9 samples
  struct Case {
    double direction_deg;
    std::vector<double> x, y;
    std::size_t upstream, downstream;
  };
  // Downwind unit vector of a meteorological direction wd: (-sin wd, -cos wd).
  const double wd = 300.0 * pi / 180.0;
  const std::vector<Case> cases = {
      {270.0, {0.0, spacing}, {0.0, 0.0}, 0, 1},
      {90.0, {0.0, spacing}, {0.0, 0.0}, 1, 0},
      {300.0, {0.0, -spacing * std::sin(wd)}, {0.0, -spacing * std::cos(wd)}, 0, 1},
  };
  for (const Case& c : cases) {
    const auto u = farm_turbulence_series(farm(c.x, c.y, kRadius, c.direction_deg, 1800.0, dt, 3));
    double peak = 0.0;
    const long lag = peak_lag(u[c.upstream], u[c.downstream], 400, &peak);
    std::cout << "[ wd " << c.direction_deg << " deg, 7 D along the wind: peak lag " << lag
              << " samples (expected " << expected_lag << "), peak correlation " << peak
              << ", at zero lag " << correlation(u[c.upstream], u[c.downstream]) << " ]\n";
    EXPECT_NEAR(static_cast<double>(lag), expected_lag, 1.0) << "wd " << c.direction_deg;
    EXPECT_GT(peak, 0.99) << "wd " << c.direction_deg;
    EXPECT_LT(correlation(u[c.upstream], u[c.downstream]), 0.6) << "wd " << c.direction_deg;
    // Frozen turbulence: the downstream turbine's series is the upstream one delayed (to the
    // linear interpolation between samples).
    const auto whole = static_cast<std::size_t>(std::floor(expected_lag));
    const double frac = expected_lag - std::floor(expected_lag);
    double max_err = 0.0;
    for (std::size_t k = whole + 1; k < u[0].size(); ++k) {
      const double delayed =
          u[c.upstream][k - whole - 1] * frac + u[c.upstream][k - whole] * (1 - frac);
      max_err = std::max(max_err, std::abs(u[c.downstream][k] - delayed));
    }
    std::cout << "[   max |downstream - upstream delayed| " << max_err << " m/s ]\n";
    EXPECT_LT(max_err, 0.05) << "wd " << c.direction_deg;
  }
}

TEST(FarmTurbulenceTest, LateralCorrelationDecreasesWithSeparationAsIecCoherencePredicts) {
  // Point series at y = 0, 1 D, 5 D side by side; n = 8192 samples = the FFT length, so the DFT
  // bins are the synthesis frequencies and the expected correlation is exact:
  //   rho(d) = sum_j S(f_j) Coh(d, f_j) / sum_j S(f_j).
  const double dt = 0.5;
  const std::size_t n = 8192;
  const double df = 1.0 / (static_cast<double>(n) * dt);
  const std::vector<double> d_m = {kDiameter, 5 * kDiameter};
  std::vector<double> rho_expected(2, 0.0);
  double s_total = 0.0;
  for (std::size_t j = 1; j < n / 2; ++j) {
    const double s = kaimal_reference(j * df);
    s_total += s;
    for (int k = 0; k < 2; ++k) rho_expected[k] += s * iec_coherence(d_m[k], j * df);
  }
  for (double& r : rho_expected) r /= s_total;
  // Low-frequency band j = 1..40 (f < 0.01 Hz): co-coherence estimate against the band's
  // spectrum-weighted IEC coherence.
  const std::size_t band = 40;
  std::vector<double> coh_expected(2, 0.0);
  double s_band = 0.0;
  for (std::size_t j = 1; j <= band; ++j) {
    const double s = kaimal_reference(j * df);
    s_band += s;
    for (int k = 0; k < 2; ++k) coh_expected[k] += s * iec_coherence(d_m[k], j * df);
  }
  for (double& c : coh_expected) c /= s_band;

  // Per seed the 1 D correlation scatters by 0.06 (over 400 seeds its mean is 0.188 for the
  // predicted 0.190), so 64 seeds average it to 0.008.
  const int seeds = 64;
  std::vector<double> rho(2, 0.0), coh(2, 0.0);
  for (int seed = 1; seed <= seeds; ++seed) {
    const auto u = farm_turbulence_series(
        farm({0, 0, 0}, {0, kDiameter, 5 * kDiameter}, 0.0, 270.0, (n - 1) * dt, dt, seed));
    ASSERT_EQ(u[0].size(), n);
    std::vector<double> re[3], im[3];
    for (int t = 0; t < 3; ++t) dft_bins(u[t], band, re[t], im[t]);
    for (int k = 0; k < 2; ++k) {
      rho[k] += correlation(u[0], u[k + 1]) / seeds;
      double cross = 0.0, p0 = 0.0, p1 = 0.0;
      for (std::size_t j = 0; j < band; ++j) {
        cross += re[0][j] * re[k + 1][j] + im[0][j] * im[k + 1][j];
        p0 += re[0][j] * re[0][j] + im[0][j] * im[0][j];
        p1 += re[k + 1][j] * re[k + 1][j] + im[k + 1][j] * im[k + 1][j];
      }
      coh[k] += cross / std::sqrt(p0 * p1) / seeds;
    }
  }
  for (int k = 0; k < 2; ++k) {
    std::cout << "[ lateral " << d_m[k] / kDiameter << " D: correlation " << rho[k]
              << " (IEC coherence predicts " << rho_expected[k] << "), co-coherence below 0.01 Hz "
              << coh[k] << " (predicted " << coh_expected[k] << "), " << seeds << " seeds ]\n";
    EXPECT_NEAR(rho[k], rho_expected[k], 0.05) << k;
    EXPECT_NEAR(coh[k], coh_expected[k], 0.08) << k;
  }
  EXPECT_GT(rho[0], 0.1);
  EXPECT_GT(rho[0], rho[1] + 0.1);
  EXPECT_GT(coh[0], coh[1] + 0.2);
}

TEST(FarmTurbulenceTest, SingleTurbineReproducesTheSingleTurbineGenerator) {
  for (const double radius : {0.0, kRadius}) {
    FarmTurbulenceParameters p = farm({1234.0}, {-567.0}, radius, 213.0, 3600.0, 0.25, 42);
    KaimalParameters k;
    k.mean_wind_m_s = kU;
    k.turbulence_intensity = kTi;
    k.rotor_radius_m = radius;
    k.duration_s = p.duration_s;
    k.dt_s = p.dt_s;
    k.seed = p.seed;
    const std::vector<double> single = rotor_effective_wind(k);
    const auto farm_series = farm_turbulence_series(p);
    ASSERT_EQ(farm_series.size(), 1u);
    std::cout << "[ one turbine, R = " << radius << " m: mean " << mean(farm_series[0])
              << " m/s, std " << stdev(farm_series[0]) << " m/s; single-turbine generator "
              << mean(single) << ", " << stdev(single) << " ]\n";
    EXPECT_NEAR(mean(farm_series[0]), kU, 1e-12);
    EXPECT_NEAR(stdev(farm_series[0]) / stdev(single), 1.0, 1e-12);
    EXPECT_TRUE(bit_identical(farm_series[0], single)) << "R = " << radius;
  }
}

TEST(FarmTurbulenceTest, NorthWindTurnsARowAlongXIntoTurbinesSideBySide) {
  const double s = 7 * kDiameter;
  // Wind from the north: a row along x is a line across the wind, exactly as a column along y
  // is in a west wind, with no delay between its turbines.
  const auto row =
      farm_turbulence_series(farm({0, s, 2 * s}, {0, 0, 0}, kRadius, 0.0, 1800.0, 0.5, 9));
  const auto column =
      farm_turbulence_series(farm({0, 0, 0}, {0, s, 2 * s}, kRadius, 270.0, 1800.0, 0.5, 9));
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(bit_identical(row[i], column[i])) << i;
  // The peak of a cross-correlation between side-by-side turbines is too broad and too noisy to
  // locate to a sample at IEC coherence, so the lag is read with a nearly perfect lateral
  // coherence (a = 1e-4): side by side the series are then nearly equal and in phase.
  FarmTurbulenceParameters north = farm({0, s, 2 * s}, {0, 0, 0}, kRadius, 0.0, 1800.0, 0.5, 9);
  north.coherence_decay = 1e-4;
  FarmTurbulenceParameters west = north;
  west.direction_deg = 270.0;
  const auto n = farm_turbulence_series(north);
  const auto w = farm_turbulence_series(west);
  for (std::size_t i = 1; i < 3; ++i) {
    double peak_north = 0.0, peak_west = 0.0;
    const long lag_north = peak_lag(n[0], n[i], 600, &peak_north);
    const long lag_west = peak_lag(w[0], w[i], 600, &peak_west);
    std::cout << "[ row along x, turbine 0 vs " << i << " (" << 7 * i
              << " D), a = 1e-4: wd 0 deg peak lag " << lag_north << " samples, correlation "
              << peak_north << "; wd 270 deg peak lag " << lag_west << " (expected "
              << i * s / kU / 0.5 << "), correlation " << peak_west << " ]\n";
    EXPECT_LE(std::abs(lag_north), 1) << i;
    EXPECT_GT(peak_north, 0.99) << i;
    EXPECT_NEAR(static_cast<double>(lag_west), i * s / kU / 0.5, 1.0) << i;
    EXPECT_GT(peak_west, 0.99) << i;
  }
}

TEST(FarmTurbulenceTest, EachLineUsesTheRotorFilterOfItsFirstTurbine) {
  // Turbines 0 (R = 89.2 m) and 1 (R = 0) share a line; turbine 2 (R = 0) is 5 D to the side.
  FarmTurbulenceParameters p =
      farm({0, 7 * kDiameter, 0}, {0, 0, 5 * kDiameter}, kRadius, 270.0, 3600.0, 0.5, 5);
  p.rotor_radius_m = {kRadius, 0.0, 0.0};
  const auto u = farm_turbulence_series(p);
  const double rotor = stdev(u[0]), behind = stdev(u[1]), point = stdev(u[2]);
  std::cout << "[ std: line of R = 89.2 m " << rotor << " m/s (its R = 0 turbine " << behind
            << "), point line " << point << " m/s, ratio " << rotor / point << " ]\n";
  EXPECT_NEAR(behind / rotor, 1.0, 0.03);
  EXPECT_NEAR(rotor / point, 0.62, 0.08);
}

TEST(FarmTurbulenceTest, ZeroTurbulenceGivesTheMeanWindExactly) {
  FarmTurbulenceParameters p =
      farm({0, 7 * kDiameter, 0}, {0, 0, 3 * kDiameter}, kRadius, 270.0, 100.0, 0.5, 3);
  p.turbulence_intensity = 0.0;
  for (const auto& row : farm_turbulence_series(p)) {
    for (const double v : row) ASSERT_EQ(v, kU);
  }
}

TEST(FarmTurbulenceTest, RejectsInvalidParameters) {
  EXPECT_THROW(farm_turbulence_series(FarmTurbulenceParameters{}), std::invalid_argument);
  const FarmTurbulenceParameters p = farm({0, 1000}, {0, 0}, kRadius, 270.0, 60.0, 0.5, 1);
  EXPECT_NO_THROW(farm_turbulence_series(p));
  auto bad = [&](auto change) {
    FarmTurbulenceParameters q = p;
    change(q);
    EXPECT_THROW(farm_turbulence_series(q), std::invalid_argument);
  };
  bad([](FarmTurbulenceParameters& q) { q.mean_wind_m_s = 0.0; });
  bad([](FarmTurbulenceParameters& q) { q.turbulence_intensity = -0.1; });
  bad([](FarmTurbulenceParameters& q) { q.length_scale_m = 0.0; });
  bad([](FarmTurbulenceParameters& q) { q.direction_deg = std::nan(""); });
  bad([](FarmTurbulenceParameters& q) { q.x_m.clear(), q.y_m.clear(), q.rotor_radius_m.clear(); });
  bad([](FarmTurbulenceParameters& q) { q.y_m.pop_back(); });
  bad([](FarmTurbulenceParameters& q) { q.rotor_radius_m.push_back(1.0); });
  bad([](FarmTurbulenceParameters& q) { q.x_m[1] = INFINITY; });
  bad([](FarmTurbulenceParameters& q) { q.rotor_radius_m[0] = -1.0; });
  bad([](FarmTurbulenceParameters& q) { q.duration_s = 0.0; });
  bad([](FarmTurbulenceParameters& q) { q.dt_s = 0.0; });
  bad([](FarmTurbulenceParameters& q) { q.dt_s = 1e-9; });
  bad([](FarmTurbulenceParameters& q) { q.coherence_decay = 0.0; });
  bad([](FarmTurbulenceParameters& q) { q.x_m[1] = 1e9; });  // 2^24 samples of advection
}

}  // namespace
}  // namespace farm::plant
