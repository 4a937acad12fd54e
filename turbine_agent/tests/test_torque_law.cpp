// TorqueLaw (turbine_agent/control/torque_law.h): each region's equation, the region boundaries,
// continuity across them, the torque limit, and the parameter checks. Parameters of the NREL
// 5 MW baseline controller (Jonkman et al. 2009, NREL/TP-500-38060 sec. 7.2), on the HSS.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "turbine_agent/control/torque_law.h"

namespace {

using farm::control::TorqueLaw;

constexpr double kRpm = 2.0 * 3.14159265358979323846 / 60.0;

TorqueLaw::Parameters nrel5mw() {
  TorqueLaw::Parameters p;
  p.region2_gain_n_m_s2 = 2.332287;
  p.cut_in_generator_speed_rad_s = 670.0 * kRpm;
  p.region2_generator_speed_rad_s = 871.0 * kRpm;
  p.rated_generator_speed_rad_s = 1173.7 * kRpm;
  p.rated_speed_fraction = 0.99;
  p.slip = 0.10;
  p.rated_power_w = 5.0e6;
  p.generator_efficiency = 0.944;
  p.max_torque_n_m = 47402.91;
  return p;
}

struct Law {
  TorqueLaw::Parameters p = nrel5mw();
  TorqueLaw law{p};
  double w_rt = p.rated_speed_fraction * p.rated_generator_speed_rad_s;
  double w_sync = w_rt / (1.0 + p.slip);
  double s25 = (p.rated_power_w / (p.generator_efficiency * w_rt)) / (w_rt - w_sync);
  double s15 = p.region2_gain_n_m_s2 * p.region2_generator_speed_rad_s *
               p.region2_generator_speed_rad_s /
               (p.region2_generator_speed_rad_s - p.cut_in_generator_speed_rad_s);
};

TEST(TorqueLaw, FollowsEachRegionsEquation) {
  const Law l;
  const auto& p = l.p;
  EXPECT_EQ(l.law.below_rated(0.5 * p.cut_in_generator_speed_rad_s), 0.0);
  const double w15 = 0.5 * (p.cut_in_generator_speed_rad_s + p.region2_generator_speed_rad_s);
  EXPECT_NEAR(l.law.below_rated(w15), l.s15 * (w15 - p.cut_in_generator_speed_rad_s), 1e-9);
  const double w2 = 1000.0 * kRpm;
  EXPECT_NEAR(l.law.below_rated(w2), p.region2_gain_n_m_s2 * w2 * w2, 1e-9);
  const double w25 = 0.5 * (l.law.transition_speed_rad_s() + l.w_rt);
  EXPECT_NEAR(l.law.below_rated(w25), l.s25 * (w25 - l.w_sync), 1e-9);
  const double w3 = 1.02 * p.rated_generator_speed_rad_s;
  EXPECT_NEAR(l.law.torque(w3, false), p.rated_power_w / (p.generator_efficiency * w3), 1e-9);
}

TEST(TorqueLaw, HandsOverWhereKOmegaSquaredMeetsTheRegion25Line) {
  const Law l;
  const double w_tr = l.law.transition_speed_rad_s();
  EXPECT_NEAR(l.p.region2_gain_n_m_s2 * w_tr * w_tr, l.s25 * (w_tr - l.w_sync), 1e-6);
  EXPECT_GT(w_tr, l.p.region2_generator_speed_rad_s);
  EXPECT_LT(w_tr, l.w_rt);
  EXPECT_DOUBLE_EQ(l.law.region3_speed_rad_s(), l.w_rt);
}

TEST(TorqueLaw, NamesTheRegionOnEachSideOfEveryBoundary) {
  const Law l;
  const auto& p = l.p;
  const double eps = 1e-9;
  EXPECT_EQ(l.law.region(p.cut_in_generator_speed_rad_s, false), 1.0);
  EXPECT_EQ(l.law.region(p.cut_in_generator_speed_rad_s + eps, false), 1.5);
  EXPECT_EQ(l.law.region(p.region2_generator_speed_rad_s - eps, false), 1.5);
  EXPECT_EQ(l.law.region(p.region2_generator_speed_rad_s, false), 2.0);
  EXPECT_EQ(l.law.region(l.law.transition_speed_rad_s() - eps, false), 2.0);
  EXPECT_EQ(l.law.region(l.law.transition_speed_rad_s(), false), 2.5);
  EXPECT_EQ(l.law.region(l.w_rt - eps, false), 2.5);
  EXPECT_EQ(l.law.region(l.w_rt, false), 3.0);
  // Pitching is region 3 whatever the speed, with the constant-power torque.
  EXPECT_EQ(l.law.region(p.region2_generator_speed_rad_s, true), 3.0);
  EXPECT_DOUBLE_EQ(l.law.torque(1000.0 * kRpm, true), l.law.constant_power(1000.0 * kRpm));
}

TEST(TorqueLaw, IsContinuousAcrossTheBoundariesBelowRegion3) {
  const Law l;
  const auto& p = l.p;
  for (double w : {p.cut_in_generator_speed_rad_s, p.region2_generator_speed_rad_s,
                   l.law.transition_speed_rad_s(), l.w_rt}) {
    const double below = l.law.below_rated(w * (1.0 - 1e-10));
    const double above = l.law.below_rated(w * (1.0 + 1e-10));
    EXPECT_NEAR(below, above, 1e-4 + 1e-7 * std::abs(above)) << "at " << w << " rad/s";
  }
}

TEST(TorqueLaw, NeverExceedsTheMaximumTorque) {
  auto p = nrel5mw();
  p.max_torque_n_m = 30000.0;
  const TorqueLaw law(p);
  for (double w = 0.0; w < 1.3 * p.rated_generator_speed_rad_s; w += 0.5) {
    EXPECT_LE(law.below_rated(w), p.max_torque_n_m);
    EXPECT_LE(law.constant_power(w), p.max_torque_n_m);
  }
  EXPECT_EQ(law.constant_power(0.0), p.max_torque_n_m);
}

TEST(TorqueLaw, RejectsInconsistentParameters) {
  auto p = nrel5mw();
  p.region2_gain_n_m_s2 = 0.0;
  EXPECT_THROW(TorqueLaw{p}, std::invalid_argument);
  p = nrel5mw();
  p.region2_generator_speed_rad_s = p.cut_in_generator_speed_rad_s;
  EXPECT_THROW(TorqueLaw{p}, std::invalid_argument);
  p = nrel5mw();
  p.slip = 0.0;
  EXPECT_THROW(TorqueLaw{p}, std::invalid_argument);
  p = nrel5mw();
  p.region2_gain_n_m_s2 = 50.0;  // K omega^2 passes rated torque long before rated speed
  EXPECT_THROW(TorqueLaw{p}, std::invalid_argument);
}

}  // namespace
