#pragma once
// The dispatcher's sum rule on one step's outputs, for the tests that
// run a FarmController or a PowerDispatcher in closed loop (with the simulated farm, or as a
// shadow of the in-process farm run):
//   C = max(0, D + u),   -D <= u <= max(0, sum_active c_i - D)        (the anti-windup bound)
//   sum_i g_i = C - shortfall                                          (allocations)
//   |sum_i min(ref_i, c_i) - (C - shortfall)| <= sum_i |b_i|           (the references sent)
//   0 <= ref_i <= P_rated,i, finite
// min(ref_i, c_i) is what the reference asks of turbine i that it can give: a saturated or
// constrained turbine may be sent more than it gives (its share, or the reference held at its
// limit). The bumpless transfers b_i are the only other difference, and they decay, so once
// they have (sum |b_i| < 1 kW) the references add up to D + u to within 1 kW.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "farm_controller/dispatch/power_dispatcher.h"

namespace farm::farmctl::testing {

// Checks the rule with gtest expectations labelled `where`; returns sum_i |b_i| (W).
inline double expect_sum_rule(const PowerDispatcher::Outputs& o,
                              const std::vector<double>& rated_power_w, const std::string& where) {
  const double d = o.demand_w, u = o.integral_w, c = o.command_w;
  const double eps = 1e-9 * std::max(1.0, std::abs(c)) + 1e-6;
  EXPECT_DOUBLE_EQ(c, std::max(0.0, d + u)) << where;
  EXPECT_GE(u, -d - eps) << where;
  EXPECT_LE(u, std::max(0.0, o.capability_w - d) + eps) << where;
  EXPECT_GE(o.shortfall_w, 0.0) << where;
  if (!o.infeasible) {
    EXPECT_EQ(o.shortfall_w, 0.0) << where;
  }
  const double deliverable = c - o.shortfall_w;
  double allocated = 0, sent = 0, transfer = 0;
  for (std::size_t i = 0; i < o.turbines.size(); ++i) {
    const auto& t = o.turbines[i];
    EXPECT_TRUE(std::isfinite(t.power_reference_w)) << where << ", turbine " << i;
    EXPECT_GE(t.power_reference_w, 0.0) << where << ", turbine " << i;
    EXPECT_LE(t.power_reference_w, rated_power_w[i]) << where << ", turbine " << i;
    allocated += t.allocated_w;
    sent += std::min(t.power_reference_w, t.capability_w);
    transfer += std::abs(t.transfer_w);
  }
  EXPECT_NEAR(allocated, deliverable, 1e-6 * std::max(1.0, c)) << where;
  EXPECT_LE(std::abs(sent - deliverable), transfer + 1e-6 * std::max(1.0, c)) << where;
  return transfer;
}

}  // namespace farm::farmctl::testing
