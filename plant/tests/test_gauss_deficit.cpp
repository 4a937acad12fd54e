// The Gaussian deficit's coefficients: GaussCoefficients' defaults are the published values
// FLORIS v4 ships for its "gauss" model, and the farm file's defaults (core::WakeSettings) are
// the same numbers, so a farm without a wake block and a source built from the defaults agree.
#include <gtest/gtest.h>

#include <cmath>

#include "core/farm/wake_settings.h"
#include "plant/wake/gauss_deficit.h"

using namespace farm;

// Bastankhah & Porte-Agel (2016), J. Fluid Mech. 806, sec. 7: alpha* = 0.58, beta* = 0.077 (the
// near-wake length); Niayifar & Porte-Agel (2016), Energies 9(9) 741: k* = 0.38 I + 0.004 (the
// wake growth rate). FLORIS v4 input defaults (wake_velocity_parameters.gauss): alpha 0.58,
// beta 0.077, ka 0.38, kb 0.004.
TEST(GaussCoefficients, DefaultsAreThePublishedValues) {
  const plant::wake::GaussCoefficients c;
  EXPECT_EQ(c.alpha, 0.58);
  EXPECT_EQ(c.beta, 0.077);
  EXPECT_EQ(c.ka, 0.38);
  EXPECT_EQ(c.kb, 0.004);
  const core::WakeSettings s;
  EXPECT_EQ(s.gauss_alpha, c.alpha);
  EXPECT_EQ(s.gauss_beta, c.beta);
  EXPECT_EQ(s.gauss_ka, c.ka);
  EXPECT_EQ(s.gauss_kb, c.kb);
}

// A source built from the defaults: far-wake onset
//   x_0 = D (1 + s) / (sqrt 2 (4 alpha I + 2 beta (1 - s))),  s = sqrt(1 - Ct),
// and expansion k = ka I + kb, with the published numbers. D = 178.3 m, Ct = 0.75 (s = 0.5),
// I = 0.06: x_0 = 178.3 1.5 / (sqrt 2 (0.1392 + 0.077)) = 874.73 m = 4.906 D, k = 0.0268.
TEST(GaussCoefficients, SourceFromTheDefaultsUsesThePublishedValues) {
  const double d = 178.3, ct = 0.75, ti = 0.06;
  const auto g = plant::wake::make_gauss_source(0.0, 0.0, 119.0, d, ct, ti, {});
  EXPECT_NEAR(g.x0_m, d * 1.5 / (std::sqrt(2.0) * (4 * 0.58 * ti + 2 * 0.077 * 0.5)), 1e-9);
  EXPECT_NEAR(g.x0_m, 874.726, 1e-3);
  EXPECT_NEAR(g.expansion, 0.38 * ti + 0.004, 1e-15);
  EXPECT_NEAR(g.expansion, 0.0268, 1e-12);
}
