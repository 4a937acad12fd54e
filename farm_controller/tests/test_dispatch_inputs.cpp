// PowerDispatcher: parameter validation and bad inputs (never a NaN reference).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "farm_controller/dispatch/power_dispatcher.h"

using namespace farm::farmctl;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

PowerDispatcher::Parameters three() {
  PowerDispatcher::Parameters p;
  p.rated_power_w = {10.0e6, 10.0e6, 10.0e6};
  p.stale_after_steps = 3;
  return p;
}

PowerDispatcher::Inputs healthy(long step, double demand_w = 12.0e6) {
  PowerDispatcher::Inputs in;
  in.step = step;
  in.demand_w = demand_w;
  for (int i = 0; i < 3; ++i) {
    in.turbines.push_back({4.0e6, 6.0e6, TurbineMode::kPowerTracking, step, true});
  }
  return in;
}

void expect_sane(const PowerDispatcher::Outputs& o) {
  for (const auto& t : o.turbines) {
    EXPECT_TRUE(std::isfinite(t.power_reference_w));
    EXPECT_GE(t.power_reference_w, 0.0);
    EXPECT_LE(t.power_reference_w, 10.0e6);
    EXPECT_FALSE(std::isnan(t.thrust_limit_n));
  }
  EXPECT_TRUE(std::isfinite(o.command_w));
  EXPECT_TRUE(std::isfinite(o.integral_w));
  EXPECT_TRUE(std::isfinite(o.farm_error_w));
}

}  // namespace

TEST(DispatchParameters, RejectsInvalidParameters) {
  const auto bad = [](auto edit) {
    auto p = three();
    edit(p);
    EXPECT_THROW(PowerDispatcher{p}, std::invalid_argument);
  };
  bad([](auto& p) { p.rated_power_w.clear(); });
  bad([](auto& p) { p.rated_power_w[1] = 0; });
  bad([](auto& p) { p.rated_power_w[1] = kNaN; });
  bad([](auto& p) { p.integral_time_s = 0; });
  bad([](auto& p) { p.integral_time_s = kNaN; });
  bad([](auto& p) { p.response_time_constant_s = -1; });
  bad([](auto& p) { p.transfer_time_constant_s = kInf; });
  bad([](auto& p) { p.stale_after_steps = -1; });
  bad([](auto& p) { p.saturation_tolerance_fraction = 1.0; });
  bad([](auto& p) { p.saturation_tolerance_w = -1.0; });
  auto ok = three();
  ok.integral_time_s = kInf;  // no integral action
  EXPECT_NO_THROW(PowerDispatcher{ok});
}

TEST(DispatchParameters, RejectsProgrammingErrorsInStep) {
  PowerDispatcher d(three());
  EXPECT_THROW(d.step(healthy(0), 0.0), std::invalid_argument);
  EXPECT_THROW(d.step(healthy(0), kNaN), std::invalid_argument);
  auto in = healthy(0);
  in.turbines.pop_back();
  EXPECT_THROW(d.step(in, 1.0), std::invalid_argument);
  in = healthy(0);
  in.thrust_limit_n = {1.0e5};
  EXPECT_THROW(d.step(in, 1.0), std::invalid_argument);
}

TEST(DispatchInputs, RejectsNaNPowerAndNegativeAvailableWithoutNaNReferences) {
  PowerDispatcher d(three());
  expect_sane(d.step(healthy(0), 1.0));
  d.take_events();

  auto in = healthy(1);
  in.turbines[0].power_w = kNaN;
  in.turbines[1].available_power_w = -1.0e6;
  in.turbines[2].available_power_w = kInf;
  const auto o = d.step(in, 1.0);
  expect_sane(o);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(o.turbines[static_cast<std::size_t>(i)].status_rejected);
  // The last valid statuses are used (fresh enough): nothing is lost, the split is unchanged.
  EXPECT_EQ(o.lost_count, 0);
  for (const auto& t : o.turbines) EXPECT_NEAR(t.share_w, 4.0e6, 1.0);
  const auto events = d.take_events();
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].turbine, 0);
  EXPECT_NE(events[1].what.find("negative available"), std::string::npos);
  EXPECT_EQ(d.state().turbines[0].rejected_statuses, 1);

  // A turbine that keeps sending garbage ages out: lost once its last valid status is stale.
  for (long k = 2; k <= 6; ++k) {
    in = healthy(k);
    in.turbines[0].power_w = kNaN;
    const auto ok = d.step(in, 1.0);
    expect_sane(ok);
    EXPECT_EQ(ok.turbines[0].lost, k > 3) << "k = " << k;
  }
}

TEST(DispatchInputs, RejectsBadDemandAndThrustLimit) {
  PowerDispatcher d(three());
  auto in = healthy(0, 12.0e6);
  in.thrust_limit_n = {kInf, 450.0e3, kInf};
  expect_sane(d.step(in, 1.0));
  for (double bad : {kNaN, -1.0e6, kInf}) {
    in = healthy(1, bad);
    in.thrust_limit_n = {kNaN, 0.0, -5.0};
    const auto o = d.step(in, 1.0);
    expect_sane(o);
    EXPECT_EQ(o.demand_w, 12.0e6);  // the last valid demand
    EXPECT_EQ(o.turbines[0].thrust_limit_n, kInf);
    EXPECT_EQ(o.turbines[1].thrust_limit_n, 450.0e3);  // the last valid limit
  }
  EXPECT_EQ(d.state().rejected_demands, 3);
  EXPECT_EQ(d.state().turbines[1].rejected_thrust_limits, 3);
  EXPECT_EQ(d.take_events().size(), 12u);
}

TEST(DispatchInputs, NoStatusYetMeansLostAndZeroDemandGivesZeroReferences) {
  PowerDispatcher d(three());
  auto in = healthy(0, 0.0);
  in.turbines[1].alive = false;
  const auto o = d.step(in, 1.0);
  expect_sane(o);
  EXPECT_TRUE(o.turbines[1].lost);
  for (const auto& t : o.turbines) EXPECT_EQ(t.power_reference_w, 0.0);
  // Every turbine lost: references decay to 0, nothing is NaN.
  PowerDispatcher d2(three());
  in = healthy(0);
  for (auto& t : in.turbines) t.alive = false;
  const auto o2 = d2.step(in, 1.0);
  expect_sane(o2);
  EXPECT_EQ(o2.lost_count, 3);
  EXPECT_EQ(o2.shortfall_w, 12.0e6);
}

TEST(DispatchInputs, MeteredFarmPowerDrivesTheIntegral) {
  // A meter at the connection point sees 1 MW more than the turbines report (e.g. a turbine that
  // is lost to the controller but still producing): the integral takes it off the command.
  PowerDispatcher d(three());
  double u = 0;
  for (long k = 0; k < 200; ++k) {
    auto in = healthy(k);
    for (auto& t : in.turbines) t.power_w = d.state().turbines[0].reference_w;
    if (k == 0)
      for (auto& t : in.turbines) t.power_w = 4.0e6;
    in.metered_farm_power_w = 3.0 * in.turbines[0].power_w + 1.0e6;
    u = d.step(in, 1.0).integral_w;
  }
  EXPECT_NEAR(u, -1.0e6, 0.01e6);
  auto in = healthy(200);
  in.metered_farm_power_w = kNaN;
  expect_sane(d.step(in, 1.0));
}
