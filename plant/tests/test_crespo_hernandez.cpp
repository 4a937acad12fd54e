// The Crespo-Hernandez added turbulence's coefficients: CrespoCoefficients' defaults are FLORIS
// v4's input-file defaults, and the farm file's defaults (core::WakeSettings) are the same.
#include <gtest/gtest.h>

#include <cmath>

#include "core/farm/wake_settings.h"
#include "plant/wake/crespo_hernandez.h"

using namespace farm;

// FLORIS v4 (wake_turbulence_parameters.crespo_hernandez, the shipped input files): initial 0.1,
// constant 0.5, ai 0.8, downstream -0.32. (Crespo & Hernandez 1996 fitted 0.73 a^0.8325
// I0^0.0325 (x/D)^-0.32; FLORIS's defaults keep the exponent of the distance and retune the
// rest.)
TEST(CrespoCoefficients, DefaultsAreFlorisValues) {
  const plant::wake::CrespoCoefficients c;
  EXPECT_EQ(c.constant, 0.5);
  EXPECT_EQ(c.ai, 0.8);
  EXPECT_EQ(c.initial, 0.1);
  EXPECT_EQ(c.downstream, -0.32);
  const core::WakeSettings s;
  EXPECT_EQ(s.ch_constant, c.constant);
  EXPECT_EQ(s.ch_ai, c.ai);
  EXPECT_EQ(s.ch_initial, c.initial);
  EXPECT_EQ(s.ch_downstream, c.downstream);
}

// I_add = 0.5 a^0.8 I0^0.1 (dx / D)^-0.32 with the defaults. a = 0.25 (Ct = 0.75), I0 = 0.06,
// dx = 7 D: 0.5 * 0.329877 * 0.754771 * 0.536499 = 0.0667891.
TEST(CrespoCoefficients, AddedTurbulenceFromTheDefaults) {
  const plant::wake::CrespoCoefficients c;
  const double a = 0.25, ti0 = 0.06, d = 178.3;
  const double factor = plant::wake::crespo_source_factor(c, a, std::pow(ti0, c.initial));
  const double added = plant::wake::crespo_added_ti(c, factor, 7 * d, d);
  EXPECT_NEAR(added, 0.5 * std::pow(a, 0.8) * std::pow(ti0, 0.1) * std::pow(7.0, -0.32), 1e-15);
  EXPECT_NEAR(added, 0.0667891, 1e-7);
}
