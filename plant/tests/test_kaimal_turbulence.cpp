// Kaimal rotor-effective turbulence: reproducibility, mean, variance, spectrum and the rotor
// filter, each against an independent evaluation (libm, brute-force integrals) in this file.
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

#include "plant/inflow/kaimal_turbulence.h"

namespace farm::plant {
namespace {

using std::numbers::pi;

KaimalParameters dtu10mw_at_11(double rotor_radius_m, double duration_s, double dt_s,
                               std::uint64_t seed) {
  KaimalParameters p;
  p.mean_wind_m_s = 11.0;
  p.turbulence_intensity = 0.1;
  p.rotor_radius_m = rotor_radius_m;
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

std::uint64_t fnv1a(const std::vector<double>& v) {
  std::uint64_t h = 1469598103934665603ull;
  for (double x : v) {
    const auto b = std::bit_cast<std::uint64_t>(x);
    for (int i = 0; i < 8; ++i) {
      h ^= (b >> (8 * i)) & 0xffu;
      h *= 1099511628211ull;
    }
  }
  return h;
}

// The Kaimal spectrum with libm's pow, independent of the implementation's portable cbrt.
double kaimal_reference(const KaimalParameters& p, double f_hz) {
  const double sigma = p.turbulence_intensity * p.mean_wind_m_s;
  const double lu = p.length_scale_m / p.mean_wind_m_s;
  return 4.0 * sigma * sigma * lu / std::pow(1.0 + 6.0 * f_hz * lu, 5.0 / 3.0);
}

// F(kappa) by brute force in the distance variable s with libm's acos/exp: Simpson on [0, 2]
// with a fine grid (the (2 - s)^(3/2) end point limits it to ~1e-11).
double disk_average_reference(double kappa) {
  const int n = 200000;
  const double h = 2.0 / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double s = i * h;
    const double p =
        (4.0 * s / pi) * (std::acos(s / 2.0) - (s / 2.0) * std::sqrt(std::max(0.0, 1 - s * s / 4)));
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += w * p * std::exp(-kappa * s);
  }
  return sum * h / 3.0;
}

double kappa_of(const KaimalParameters& p, double f_hz) {
  const double a = f_hz / p.mean_wind_m_s, b = 0.12 / p.length_scale_m;
  return 12.0 * std::sqrt(a * a + b * b) * p.rotor_radius_m;
}

// One-sided periodogram of the fluctuation at DFT bin j of an N-sample record:
// S(f_j) = 2 |Y_j|^2 dt / N, which for N = FFT length recovers the synthesis spectrum per bin.
double periodogram(const std::vector<double>& u, double dt_s, std::size_t j) {
  const double m = mean(u);
  const std::size_t n = u.size();
  double re = 0.0, im = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double arg = 2.0 * pi * static_cast<double>((j * k) % n) / static_cast<double>(n);
    re += (u[k] - m) * std::cos(arg);
    im -= (u[k] - m) * std::sin(arg);
  }
  return 2.0 * (re * re + im * im) * dt_s / static_cast<double>(n);
}

TEST(KaimalTurbulenceTest, SameSeedGivesBitIdenticalSeries) {
  const KaimalParameters p = dtu10mw_at_11(89.2, 600.0, 0.1, 7);
  const std::vector<double> a = rotor_effective_wind(p);
  const std::vector<double> b = rotor_effective_wind(p);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a[i]), std::bit_cast<std::uint64_t>(b[i])) << i;
  }
}

TEST(KaimalTurbulenceTest, OtherSeedGivesOtherSeries) {
  const std::vector<double> a = rotor_effective_wind(dtu10mw_at_11(89.2, 600.0, 0.1, 7));
  const std::vector<double> b = rotor_effective_wind(dtu10mw_at_11(89.2, 600.0, 0.1, 8));
  ASSERT_EQ(a.size(), b.size());
  std::size_t differ = 0;
  double max_diff = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    differ += a[i] != b[i];
    max_diff = std::max(max_diff, std::abs(a[i] - b[i]));
  }
  EXPECT_GT(differ, a.size() * 99 / 100);
  EXPECT_GT(max_diff, 0.3);
}

// Recorded on x86-64 Debian 12 (GCC 12, FFTW 3.3.10) with the project's flags; a change here
// means the series is no longer the one earlier results were computed with, or the machine
// rounds differently, which the determinism rule forbids.
TEST(KaimalTurbulenceTest, SeriesMatchesTheRecordedGoldenBits) {
  const std::vector<double> rotor = rotor_effective_wind(dtu10mw_at_11(89.2, 60.0, 0.5, 42));
  ASSERT_EQ(rotor.size(), 121u);
  EXPECT_EQ(rotor[0], 0x1.6fb0a3ff0a405p+3);
  EXPECT_EQ(rotor[1], 0x1.709be2381694cp+3);
  EXPECT_EQ(rotor[60], 0x1.55519190135ecp+3);
  EXPECT_EQ(rotor[120], 0x1.6945afd9c58fap+3);
  EXPECT_EQ(fnv1a(rotor), 0x4d78583ade0ea3a9ull);
  const std::vector<double> point = rotor_effective_wind(dtu10mw_at_11(0.0, 60.0, 0.5, 42));
  EXPECT_EQ(point[0], 0x1.92add85e1275bp+3);
  EXPECT_EQ(fnv1a(point), 0x124e60dd3cd3ce85ull);
}

TEST(KaimalTurbulenceTest, SampleTimesAreMultiplesOfDtUpToTheDuration) {
  EXPECT_EQ(rotor_effective_wind(dtu10mw_at_11(89.2, 600.0, 0.1, 1)).size(), 6001u);
  EXPECT_EQ(rotor_effective_wind(dtu10mw_at_11(89.2, 10.0, 3.0, 1)).size(), 5u);  // ceil(3.33)
  EXPECT_EQ(rotor_effective_wind(dtu10mw_at_11(89.2, 1.0, 0.1, 1)).size(), 11u);
}

TEST(KaimalTurbulenceTest, MeanIsTheMeanWind) {
  for (const double r : {0.0, 89.2}) {
    const std::vector<double> u = rotor_effective_wind(dtu10mw_at_11(r, 600.0, 0.1, 3));
    EXPECT_NEAR(mean(u), 11.0, 1e-12);
  }
}

TEST(KaimalTurbulenceTest, ZeroTurbulenceGivesTheMeanWindExactly) {
  KaimalParameters p = dtu10mw_at_11(89.2, 100.0, 0.1, 3);
  p.turbulence_intensity = 0.0;
  for (const double u : rotor_effective_wind(p)) ASSERT_EQ(u, 11.0);
}

TEST(KaimalTurbulenceTest, PointStdMatchesTurbulenceIntensity) {
  // One hour at 4 Hz: the unresolved band (periods beyond the record, above 2 Hz) is ~3 % of
  // the variance.
  const double sigma = 1.1;
  double sum_std = 0.0;
  const int seeds = 5;
  for (int seed = 1; seed <= seeds; ++seed) {
    const double s = stdev(rotor_effective_wind(dtu10mw_at_11(0.0, 3600.0, 0.25, seed)));
    EXPECT_NEAR(s / sigma, 1.0, 0.05) << "seed " << seed;
    sum_std += s;
  }
  const double measured = sum_std / seeds;
  EXPECT_NEAR(measured / sigma, 1.0, 0.03);
  // And it is what the resolved band of the spectrum predicts (M = 16384 samples).
  const KaimalParameters p = dtu10mw_at_11(0.0, 3600.0, 0.25, 1);
  const double df = 1.0 / (16384 * 0.25);
  double var = 0.0;
  for (int j = 1; j < 8192; ++j) var += kaimal_reference(p, j * df) * df;
  EXPECT_NEAR(measured / std::sqrt(var), 1.0, 0.01);
}

TEST(KaimalTurbulenceTest, SpectrumFollowsKaimalAndTheRotorFilter) {
  // N = 16384 samples = the FFT length, so DFT bins are the synthesis frequencies.
  const double dt = 0.25;
  const std::size_t n = 16384;
  const double df = 1.0 / (static_cast<double>(n) * dt);
  for (const double radius : {0.0, 89.2}) {
    const KaimalParameters p = dtu10mw_at_11(radius, (n - 1) * dt, dt, 11);
    const std::vector<double> u = rotor_effective_wind(p);
    ASSERT_EQ(u.size(), n);
    for (const double f_hz : {0.003, 0.02, 0.1, 0.5, 1.5}) {
      const auto center = static_cast<std::size_t>(std::lround(f_hz / df));
      double est = 0.0, expected = 0.0;
      for (std::size_t j = center - 5; j <= center + 5; ++j) {
        est += periodogram(u, dt, j);
        const double f = static_cast<double>(j) * df;
        const double filter = radius == 0.0 ? 1.0 : disk_average_reference(kappa_of(p, f));
        expected += kaimal_reference(p, f) * filter;
      }
      EXPECT_NEAR(est / expected, 1.0, 0.01) << "R = " << radius << " m, f = " << f_hz << " Hz";
    }
  }
  // The spectrum's own shape: a decade of frequency in the inertial range drops by 10^(5/3).
  const KaimalParameters p = dtu10mw_at_11(0.0, 600.0, 0.1, 1);
  EXPECT_DOUBLE_EQ(kaimal_spectrum_m2_s(p, 0.0), 4.0 * 1.1 * 1.1 * (340.2 / 11.0));
  EXPECT_NEAR(kaimal_spectrum_m2_s(p, 10.0) / kaimal_spectrum_m2_s(p, 100.0),
              std::pow(10.0, 5.0 / 3.0), 0.01 * std::pow(10.0, 5.0 / 3.0));
  for (const double f : {1e-4, 0.01, 0.3, 2.0, 40.0}) {
    EXPECT_NEAR(kaimal_spectrum_m2_s(p, f) / kaimal_reference(p, f), 1.0, 1e-14) << f;
  }
}

TEST(KaimalTurbulenceTest, RotorFilterMatchesTheBruteForceDiskAverage) {
  const KaimalParameters p = dtu10mw_at_11(89.2, 600.0, 0.1, 1);
  // Both sides of the switch from quadrature to the asymptotic series at kappa = 30.
  for (const double f : {0.0, 0.01, 0.05, 0.1, 0.2, 0.3, 0.305, 0.31, 0.32, 0.6, 2.0, 5.0}) {
    const double ref = disk_average_reference(kappa_of(p, f));
    EXPECT_NEAR(rotor_averaging_filter(p, f) / ref, 1.0, 1e-9) << "f = " << f;
  }
  KaimalParameters point = p;
  point.rotor_radius_m = 0.0;
  EXPECT_EQ(rotor_averaging_filter(point, 0.7), 1.0);
  double previous = 2.0;
  for (double f = 0.0; f < 5.0; f += 0.01) {
    const double g = rotor_averaging_filter(p, f);
    EXPECT_LT(g, previous) << f;
    EXPECT_GT(g, 0.0);
    previous = g;
  }
  // High frequency: F ~ 2 / kappa^2 (the eddies smaller than the rotor cancel).
  const double kappa = kappa_of(p, 20.0);
  EXPECT_NEAR(rotor_averaging_filter(p, 20.0) * kappa * kappa / 2.0, 1.0, 0.01);
}

TEST(KaimalTurbulenceTest, RotorFilterSlopeAtZeroIsTheMeanDistanceInADisk) {
  // F(kappa) = E[exp(-kappa s)] = 1 - kappa E[s] + kappa^2 E[s^2] / 2 - ..., with the disk line
  // picking moments E[s] = 128 / (45 pi) and E[s^2] = 1 (unit disk): an independent check of
  // the distance distribution itself.
  KaimalParameters p = dtu10mw_at_11(1.0, 600.0, 0.1, 1);
  p.length_scale_m = 1e300;  // kappa = 12 f R / U
  const double kappa = 1e-3;
  const double f = kappa * p.mean_wind_m_s / 12.0;
  const double g = rotor_averaging_filter(p, f);
  const double mean_distance = 128.0 / (45.0 * pi);
  EXPECT_NEAR((1.0 - g) / kappa, mean_distance, 1e-3);
  EXPECT_NEAR((g - 1.0 + kappa * mean_distance) / (kappa * kappa / 2.0), 1.0, 0.01);
}

TEST(KaimalTurbulenceTest, RotorFilterReducesTheStd) {
  const int seeds = 5;
  double ratio_sum = 0.0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const double point = stdev(rotor_effective_wind(dtu10mw_at_11(0.0, 3600.0, 0.25, seed)));
    const double rotor = stdev(rotor_effective_wind(dtu10mw_at_11(89.2, 3600.0, 0.25, seed)));
    EXPECT_LT(rotor, 0.7 * point) << "seed " << seed;
    ratio_sum += rotor / point;
  }
  const double measured = ratio_sum / seeds;
  // Expected from the spectra: sqrt(int S F df / int S df) over the resolved band.
  const KaimalParameters p = dtu10mw_at_11(89.2, 3600.0, 0.25, 1);
  const double df = 1.0 / (16384 * 0.25);
  double point_var = 0.0, rotor_var = 0.0;
  for (int j = 1; j < 8192; ++j) {
    const double s = kaimal_reference(p, j * df) * df;
    point_var += s;
    rotor_var += s * rotor_averaging_filter(p, j * df);
  }
  const double expected = std::sqrt(rotor_var / point_var);
  std::cout << "[ std ratio rotor/point, U = 11 m/s, TI = 0.1, R = 89.2 m, 1 h at 4 Hz: measured "
            << measured << " (5 seeds), from the spectra " << expected << " ]\n";
  ::testing::Test::RecordProperty("std_ratio_rotor_over_point", std::to_string(measured));
  EXPECT_NEAR(measured, expected, 0.02);
  EXPECT_NEAR(measured, 0.62, 0.03);
}

TEST(KaimalTurbulenceTest, TurbulentWindSignalInterpolatesTheSamples) {
  const KaimalParameters p = dtu10mw_at_11(89.2, 60.0, 0.5, 5);
  const std::vector<double> u = rotor_effective_wind(p);
  const farm::core::SignalPtr s = make_turbulent_wind(p);
  for (std::size_t k = 0; k < u.size(); ++k) ASSERT_EQ(s->at(static_cast<double>(k) * 0.5), u[k]);
  EXPECT_DOUBLE_EQ(s->at(10.25), 0.5 * (u[20] + u[21]));
  EXPECT_EQ(s->at(-3.0), u.front());
  EXPECT_EQ(s->at(1e4), u.back());
}

TEST(KaimalTurbulenceTest, RejectsInvalidParameters) {
  EXPECT_THROW(rotor_effective_wind(KaimalParameters{}), std::invalid_argument);  // NaN = unset
  KaimalParameters p = dtu10mw_at_11(89.2, 60.0, 0.5, 5);
  auto bad = [&](auto change) {
    KaimalParameters q = p;
    change(q);
    EXPECT_THROW(rotor_effective_wind(q), std::invalid_argument);
  };
  bad([](KaimalParameters& q) { q.mean_wind_m_s = 0.0; });
  bad([](KaimalParameters& q) { q.turbulence_intensity = -0.1; });
  bad([](KaimalParameters& q) { q.length_scale_m = 0.0; });
  bad([](KaimalParameters& q) { q.rotor_radius_m = -1.0; });
  bad([](KaimalParameters& q) { q.rotor_radius_m = std::nan(""); });
  bad([](KaimalParameters& q) { q.duration_s = 0.0; });
  bad([](KaimalParameters& q) { q.dt_s = 0.0; });
  bad([](KaimalParameters& q) { q.dt_s = 1e-9; });  // 6e10 samples
}

}  // namespace
}  // namespace farm::plant
