// Margins computed on a sampled frequency response, against a loop whose margins are known in
// closed form: L(s) = k / (s (s + 1) (s + 2)), phase -180 deg at w = sqrt(2) where |L| = k / 6.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "turbine_agent/control/loop_margins.h"

using namespace farm;

namespace {
struct Sampled {
  std::vector<double> w;
  std::vector<std::complex<double>> l;
};
Sampled third_order(double k) {
  Sampled s;
  for (int i = 0; i < 4000; ++i) {
    const double w = 1e-3 * std::pow(1e5, i / 3999.0);
    const std::complex<double> jw(0, w);
    s.w.push_back(w);
    s.l.push_back(k / (jw * (jw + 1.0) * (jw + 2.0)));
  }
  return s;
}
}  // namespace

TEST(SampledLoopMargins, GainMarginAtThePhaseCrossoverOfAKnownLoop) {
  const auto s = third_order(2.0);
  const auto m = control::sampled_loop_margins(s.w, s.l);
  EXPECT_NEAR(m.gain_margin_db, 20 * std::log10(6.0 / 2.0), 0.01);
  EXPECT_NEAR(m.phase_crossover_rad_s, std::sqrt(2.0), 0.005);
  // At the gain crossover |L| = 1 and the phase margin is 180 deg + arg L there.
  const std::complex<double> jw(0, m.crossover_rad_s);
  const auto l = 2.0 / (jw * (jw + 1.0) * (jw + 2.0));
  EXPECT_NEAR(std::abs(l), 1.0, 0.005);
  EXPECT_NEAR(m.phase_margin_deg, 180.0 + std::arg(l) * 180.0 / M_PI, 0.1);
  EXPECT_GT(m.sensitivity_peak, 1.0);
}

TEST(SampledLoopMargins, AnUnstableGainShowsNegativeMargins) {
  const auto s = third_order(12.0);  // twice the critical gain 6
  const auto m = control::sampled_loop_margins(s.w, s.l);
  EXPECT_NEAR(m.gain_margin_db, -20 * std::log10(2.0), 0.01);
  EXPECT_LT(m.phase_margin_deg, 0.0);
}

TEST(SampledLoopMargins, RejectsMismatchedGrids) {
  EXPECT_THROW(control::sampled_loop_margins({1.0, 2.0}, {1.0}), std::invalid_argument);
}

TEST(ThrustLoopResponse, IsThePiTimesTheThrustResponsePlusTheFeedforwardPath) {
  const std::vector<double> w{0.1, 1.0};
  const std::vector<std::complex<double>> g_f{{0.2, -0.1}, {0.05, -0.02}};
  const std::vector<std::complex<double>> g_v{{1e-7, 0}, {0, -1e-7}};
  control::ThrustLoopGains k{2.0, 0.3, 4.0e5, 0.01, 0.05};
  const auto l = control::thrust_loop_response(w, g_f, g_v, k);
  for (std::size_t i = 0; i < w.size(); ++i) {
    const auto z_inv = std::polar(1.0, -w[i] * 0.05);
    const auto pi = 2.0 + 0.3 * 0.05 / (1.0 - z_inv);
    const auto filter = 0.01 / (1.0 - 0.99 * z_inv);
    EXPECT_NEAR(std::abs(l[i] - (pi * g_f[i] + 4.0e5 * filter * g_v[i])), 0.0, 1e-12);
  }
}
