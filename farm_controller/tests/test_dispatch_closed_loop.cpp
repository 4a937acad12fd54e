// PowerDispatcher in closed loop with the simulated farm of first-order turbines (sim_farm.h):
// tracking, redistribution, its baseline, anti-windup, lost and returning turbines, bumpless
// transfer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/signals/signal.h"
#include "farm_controller/dispatch/power_dispatcher.h"
#include "sim_farm.h"
#include "sum_rule.h"

using namespace farm::farmctl;
using namespace farm::farmctl::testing;

namespace {

std::vector<double> at_fraction(const SimFarm& f, double fraction) {
  std::vector<double> p;
  for (const auto& t : f.turbines()) p.push_back(fraction * t.available_w);
  return p;
}

double max_reference_jump(const RunLog& log, double from_s, double until_s) {
  double m = 0;
  for (std::size_t k = 1; k < log.t_s.size(); ++k) {
    if (log.t_s[k] < from_s || log.t_s[k] > until_s) continue;
    for (std::size_t i = 0; i < log.outputs[k].turbines.size(); ++i) {
      m = std::max(m, std::abs(log.outputs[k].turbines[i].power_reference_w -
                               log.outputs[k - 1].turbines[i].power_reference_w));
    }
  }
  return m;
}

// Farm power shortfall D - P, averaged over [from_s, until_s).
double mean_shortfall(const RunLog& log, double from_s, double until_s) {
  double s = 0;
  long n = 0;
  for (std::size_t k = 0; k < log.t_s.size(); ++k) {
    if (log.t_s[k] < from_s || log.t_s[k] >= until_s) continue;
    s += log.demand_w[k] - log.farm_power_w[k];
    ++n;
  }
  return s / static_cast<double>(n);
}

double redistributed_energy_j(const RunLog& log) {
  double e = 0;
  for (double x : log.redistributed_w) e += x * SimFarm::kControlStepS * SimFarm::kPeriodSteps;
  return e;
}

}  // namespace

// Demand 70 % of the farm's available power plus 5 % of it times the AGC test signal.
TEST(DispatchTracking, FarmTracksRegulationDemandBelowCapacity) {
  SimFarm farm(row5());
  PowerDispatcher d(parameters_for(farm));
  const double p_av = farm.available_sum_w();
  const auto r = farm::core::make_scaled(
      [] {
        auto s = farm::core::read_csv_series(farm::core::default_agc_signal_path(), "time_s", "r");
        return farm::core::make_time_series(s.times_s, s.values,
                                            farm::core::Interpolation::kLinear);
      }(),
      0.0, 1.0, 0.0);
  const auto log = farm.run(
      d, 1200.0, [&](double t, const auto&) { return 0.70 * p_av + 0.05 * p_av * r->at(t); },
      at_fraction(farm, 1.0));
  EXPECT_LT(relative_rms(log, 60.0), 0.02);
  // The transient itself is short: within 2 % RMS already from 30 s.
  EXPECT_LT(relative_rms(log, 30.0), 0.02);
  for (const auto& o : log.outputs) {
    EXPECT_EQ(o.lost_count, 0);
    EXPECT_FALSE(o.infeasible);
  }
}

// Every turbine delivers 96 % of its reference (losses nobody modelled): the integral action
// removes the steady farm error that the open split leaves.
TEST(DispatchTracking, IntegralActionRemovesSteadyMismatch) {
  const auto run = [](double integral_time_s) {
    auto turbines = row5();
    for (auto& t : turbines) t.gain = 0.96;
    SimFarm farm(turbines);
    auto p = parameters_for(farm);
    p.integral_time_s = integral_time_s;
    PowerDispatcher d(p);
    return farm.run(
        d, 400.0, [](double, const auto&) { return 20.0e6; }, at_fraction(farm, 0.7));
  };
  const RunLog with = run(20.0);
  const RunLog without = run(kInf);
  EXPECT_LT(relative_rms(with, 200.0), 0.002);
  EXPECT_GT(relative_rms(without, 200.0), 0.035);  // the 4 % that the integral removes
  // u settles at D (1 - 0.96) / 0.96.
  EXPECT_NEAR(with.outputs.back().integral_w, 20.0e6 * 0.04 / 0.96, 0.01e6);
}

// Sum rule: the expected deliveries add up to the command C = D + u when the farm can give it,
// no reference exceeds the rated power, and every reference is finite.
TEST(DispatchTracking, SumRuleAndRatedBound) {
  auto turbines = row5();
  for (auto& t : turbines) t.gain = 0.97;
  turbines[0].thrust_cap_w = 3.0e6;
  turbines[0].thrust_from_s = 200.0;
  SimFarm farm(turbines);
  PowerDispatcher d(parameters_for(farm));
  const auto log = farm.run(
      d, 600.0, [](double t, const auto&) { return t < 400 ? 21.0e6 : 27.0e6; },
      at_fraction(farm, 0.7));
  long feasible = 0;
  for (const auto& o : log.outputs) {
    expect_sum_rule(o, farm.rated(), "sum rule");
    double allocated = 0;
    for (const auto& t : o.turbines) {
      allocated += t.allocated_w;
      EXPECT_TRUE(std::isfinite(t.power_reference_w));
      EXPECT_GE(t.power_reference_w, 0.0);
      EXPECT_LE(t.power_reference_w, 10.0e6);
    }
    EXPECT_DOUBLE_EQ(o.command_w, std::max(0.0, o.demand_w + o.integral_w));
    EXPECT_LE(o.integral_w, std::max(0.0, o.capability_w - o.demand_w) + 1e-6);
    if (!o.infeasible) {
      ++feasible;
      EXPECT_NEAR(allocated, o.command_w, 1e-6 * o.command_w);
    } else {
      EXPECT_NEAR(allocated, o.command_w - o.shortfall_w, 1e-6 * o.command_w);
    }
  }
  EXPECT_GT(feasible, 300);
}

// Turbine 1 (index 0) becomes thrust limited at 300 s and can give only 3 MW of its 5.6 MW
// share: the others take over the shortfall and the farm keeps tracking.
TEST(DispatchRedistribution, OthersTakeOverThrustLimitedShortfall) {
  auto turbines = row5();
  turbines[0].thrust_cap_w = 3.0e6;
  turbines[0].thrust_from_s = 300.0;
  SimFarm farm(turbines);
  PowerDispatcher d(parameters_for(farm));
  const double demand = 0.7 * farm.available_sum_w();
  const auto log = farm.run(
      d, 1200.0, [&](double, const auto&) { return demand; }, at_fraction(farm, 0.7));
  EXPECT_LT(relative_rms(log, 60.0), 0.02);
  EXPECT_LT(std::abs(mean_shortfall(log, 400.0, 1200.0)), 0.001 * demand);
  // 5.6 - 3 = 2.6 MW moved for 900 s.
  EXPECT_NEAR(redistributed_energy_j(log) / 3.6e9, 2.6 * 900.0 / 3600.0, 0.02);
  const auto& last = log.outputs.back();
  EXPECT_TRUE(last.turbines[0].thrust_limited);
  EXPECT_TRUE(last.turbines[0].saturated);
  EXPECT_NEAR(last.turbines[0].power_reference_w, 0.7 * 8.0e6, 1.0);  // keeps its share
  EXPECT_NEAR(log.power_w.back()[0], 3.0e6, 1e3);
  double others = 0;
  for (std::size_t i = 1; i < 5; ++i) {
    others += log.power_w.back()[i];
    EXPECT_FALSE(last.turbines[i].saturated);
    EXPECT_LE(last.turbines[i].power_reference_w, turbines[i].available_w);
  }
  EXPECT_NEAR(others, demand - 3.0e6, 0.01e6);
}

// The study's baseline: without redistribution each turbine keeps its share, and the farm misses
// the demand by (at least) what the constrained turbine cannot give.
TEST(DispatchRedistribution, BaselineMissesDemandByConstrainedTurbinesLoss) {
  const auto run = [](bool redistribution) {
    auto turbines = row5();
    turbines[0].thrust_cap_w = 3.0e6;
    turbines[0].thrust_from_s = 300.0;
    SimFarm farm(turbines);
    PowerDispatcher d(parameters_for(farm, redistribution));
    const double demand = 0.7 * farm.available_sum_w();
    return farm.run(
        d, 900.0, [=](double, const auto&) { return demand; }, at_fraction(farm, 0.7));
  };
  const RunLog base = run(false);
  const RunLog redis = run(true);
  double loss = 0;  // the constrained turbine's loss: share - power, mean over [400, 900)
  long n = 0;
  for (std::size_t k = 0; k < base.t_s.size(); ++k) {
    if (base.t_s[k] < 400.0) continue;
    loss += base.outputs[k].turbines[0].share_w - base.power_w[k][0];
    ++n;
  }
  loss /= static_cast<double>(n);
  EXPECT_NEAR(loss, 2.6e6, 0.01e6);
  EXPECT_GE(mean_shortfall(base, 400.0, 900.0), loss * (1.0 - 1e-6));
  EXPECT_EQ(redistributed_energy_j(base), 0.0);
  EXPECT_LT(mean_shortfall(redis, 400.0, 900.0), 0.01 * loss);
}

// Turbine 0 is under a thrust limit that allows 5 MW, more than its 4.8 MW share, and turbine 1
// is limited to 2 MW of its 3.0 MW share. By default turbine 0 is not handed part of turbine 1's
// deficit: it keeps its share, below its limit, and the healthy ones carry it. Asked to take over
// (limited_turbines_take_over), it is pushed into its limit, and is then held there (once, for
// good: hold_at_limit). Without the hold it chatters: in its limit it stops giving headroom, its
// reference falls back to its share, it leaves the limit, gives headroom again, and so on.
TEST(DispatchRedistribution, LimitedTurbinesAreNotAskedToTakeOver) {
  struct Result {
    int switches = 0;
    RunLog log;
  };
  const auto run = [](bool limited_turbines_take_over, bool hold_at_limit) {
    auto turbines = row5();
    turbines[0].thrust_cap_w = 5.0e6;
    turbines[0].thrust_from_s = 100.0;
    turbines[1].thrust_cap_w = 2.0e6;
    turbines[1].thrust_from_s = 100.0;
    SimFarm farm(turbines);
    auto p = parameters_for(farm);
    p.limited_turbines_take_over = limited_turbines_take_over;
    p.hold_at_limit = hold_at_limit;
    PowerDispatcher d(p);
    Result r;
    r.log = farm.run(
        d, 900.0, [](double, const auto&) { return 18.6e6; }, at_fraction(farm, 0.6));
    EXPECT_LT(relative_rms(r.log, 200.0), 0.01);
    for (std::size_t k = 1; k < r.log.t_s.size(); ++k) {
      if (r.log.t_s[k] > 100.0 && r.log.outputs[k].turbines[0].thrust_limited !=
                                      r.log.outputs[k - 1].turbines[0].thrust_limited) {
        ++r.switches;
      }
    }
    return r;
  };
  const Result by_default = run(false, true);
  EXPECT_EQ(by_default.switches, 0);  // never in its limit
  const auto& last = by_default.log.outputs.back().turbines[0];
  EXPECT_FALSE(last.held);
  EXPECT_EQ(last.redistributed_w, 0.0);
  EXPECT_NEAR(last.power_reference_w, 4.8e6, 1.0);  // its share
  const Result take_over = run(true, true);
  EXPECT_EQ(take_over.switches, 1);  // into its limit once, for good
  EXPECT_TRUE(take_over.log.outputs.back().turbines[0].held);
  EXPECT_NEAR(take_over.log.power_w.back()[0], 5.0e6, 1e3);  // what its limit allows
  EXPECT_GT(run(true, false).switches, 20);
}

// The known problem of the share in miniature: turbine 0 is limited from 100 s to the 3 MW its
// thrust limit allows, then the demand falls at 300 s so that its share (2.3 MW) is below that.
// Held at the reference that took it to its limit, it stays there and gives its 3 MW, the healthy
// ones the rest; sent its share instead (hold_at_limit: false), it leaves its limit and gives 2.3
// MW.
TEST(DispatchHold, ConstrainedTurbineStaysAtItsLimitWhenItsShareFalls) {
  const auto run = [](bool hold_at_limit) {
    auto turbines = row5();
    turbines[0].thrust_cap_w = 3.0e6;
    turbines[0].thrust_from_s = 100.0;
    SimFarm farm(turbines);
    auto p = parameters_for(farm);
    p.hold_at_limit = hold_at_limit;
    PowerDispatcher d(p);
    const auto log = farm.run(
        d, 600.0, [](double t, const auto&) { return t < 300.0 ? 21.7e6 : 9.0e6; },
        at_fraction(farm, 0.7));
    for (std::size_t k = 0; k < log.t_s.size(); ++k) {
      expect_sum_rule(log.outputs[k], farm.rated(), "t = " + std::to_string(log.t_s[k]));
    }
    EXPECT_LT(relative_rms(log, 360.0), 0.002);
    return log;
  };
  const RunLog held = run(true);
  const auto& last = held.outputs.back();
  EXPECT_TRUE(last.turbines[0].held);
  EXPECT_TRUE(last.turbines[0].thrust_limited);
  EXPECT_NEAR(last.turbines[0].share_w, 9.0e6 * 8.0 / 31.0, 0.01e6);
  EXPECT_NEAR(held.power_w.back()[0], 3.0e6, 1e3);                    // what its limit allows
  EXPECT_NEAR(last.turbines[0].power_reference_w, 0.7 * 8.0e6, 1.0);  // held since 100 s
  EXPECT_LT(last.deficit_w, 0.0);  // it gives more than its share: the others give less
  EXPECT_NEAR(last.redistributed_w, last.deficit_w, 1.0);
  for (std::size_t k = 0; k < held.t_s.size(); ++k) {
    if (held.t_s[k] >= 101.0) {
      EXPECT_TRUE(held.outputs[k].turbines[0].thrust_limited) << "t = " << held.t_s[k];
    }
  }
  const RunLog share = run(false);
  EXPECT_FALSE(share.outputs.back().turbines[0].thrust_limited);
  EXPECT_NEAR(share.power_w.back()[0], 9.0e6 * 8.0 / 31.0, 0.01e6);
}

// The demand falls to 2 MW, less than the 3 MW the held turbine gives at its limit: the healthy
// ones go to 0 and the held one is scaled down to the demand (it leaves its limit), then follows
// the demand back up.
TEST(DispatchHold, HeldTurbineGivesWayWhenItAloneExceedsTheDemand) {
  auto turbines = row5();
  turbines[0].thrust_cap_w = 3.0e6;
  turbines[0].thrust_from_s = 100.0;
  SimFarm farm(turbines);
  PowerDispatcher d(parameters_for(farm));
  const auto log = farm.run(
      d, 900.0,
      [](double t, const auto&) {
        if (t < 300.0) return 21.7e6;
        return t < 600.0 ? 2.0e6 : 15.0e6;
      },
      at_fraction(farm, 0.7));
  for (std::size_t k = 0; k < log.t_s.size(); ++k) {
    const double t = log.t_s[k];
    expect_sum_rule(log.outputs[k], farm.rated(), "t = " + std::to_string(t));
    if (t >= 100.0) {
      EXPECT_TRUE(log.outputs[k].turbines[0].held) << "t = " << t;
    }
  }
  EXPECT_LT(relative_rms(log, 400.0, 600.0), 0.002);
  EXPECT_LT(relative_rms(log, 700.0), 0.002);
  std::size_t k599 = 0;
  while (log.t_s[k599] < 599.0) ++k599;
  const auto& low = log.outputs[k599];
  EXPECT_FALSE(low.turbines[0].thrust_limited);
  EXPECT_NEAR(low.turbines[0].power_reference_w, 2.0e6, 0.01e6);
  for (std::size_t i = 1; i < 5; ++i) EXPECT_LT(low.turbines[i].power_reference_w, 0.01e6);
  // Back up: its share (3.9 MW) is above its limit again, so it is asked for that and is back at
  // its limit, held; the healthy ones carry the rest.
  const auto& last = log.outputs.back();
  EXPECT_TRUE(last.turbines[0].thrust_limited);
  EXPECT_NEAR(log.power_w.back()[0], 3.0e6, 1e3);
}

// Equal split: waked turbines whose equal share exceeds their available power run greedy, and
// what they miss goes to the others.
TEST(DispatchRedistribution, EqualSplitMovesGreedyTurbinesDeficit) {
  SimFarm farm(row5());
  auto p = parameters_for(farm);
  p.split = Split::kEqual;
  PowerDispatcher d(p);
  const double demand = 27.0e6;  // 5.4 MW each: more than turbine 2's 5.0 MW
  const auto log = farm.run(
      d, 600.0, [&](double, const auto&) { return demand; }, at_fraction(farm, 0.7));
  EXPECT_LT(relative_rms(log, 60.0), 0.02);
  const auto& last = log.outputs.back();
  EXPECT_NEAR(last.turbines[0].share_w, 5.4e6, 1.0);
  EXPECT_TRUE(last.turbines[1].saturated);  // 5.0 MW available, share 5.4 MW
  EXPECT_NEAR(last.redistributed_w, 0.4e6, 1e3);
  EXPECT_NEAR(log.power_w.back()[1], 5.0e6, 1e3);
}

// Demand above what the farm can give saturates every turbine; the integrator does not wind up,
// and when the demand falls back the farm tracks again within 60 s without overshoot > 5 %.
TEST(DispatchAntiWindup, TracksAgainAfterDemandAboveCapacity) {
  auto turbines = row5();
  for (auto& t : turbines) t.gain = 0.96;  // so that the integral is busy before and after
  SimFarm farm(turbines);
  PowerDispatcher d(parameters_for(farm));
  const double low = 20.0e6, high = 40.0e6;  // the farm has 31 MW
  const auto log = farm.run(
      d, 900.0, [&](double t, const auto&) { return t >= 200.0 && t < 500.0 ? high : low; },
      at_fraction(farm, 0.7));
  double max_abs_integral = 0;
  for (std::size_t k = 0; k < log.t_s.size(); ++k) {
    const double t = log.t_s[k];
    const auto& o = log.outputs[k];
    if (t >= 260.0 && t < 500.0) {
      EXPECT_EQ(o.saturated_count, 5) << "t = " << t;
      EXPECT_TRUE(o.infeasible);
      EXPECT_NEAR(log.farm_power_w[k], farm.available_sum_w(), 0.01e6);
      max_abs_integral = std::max(max_abs_integral, std::abs(o.integral_w));
    }
    if (t >= 500.0) {
      EXPECT_GE(log.farm_power_w[k], 0.95 * low) << "t = " << t;  // no undershoot past 5 %
      if (t >= 560.0) {
        EXPECT_LT(std::abs(log.farm_power_w[k] - low), 0.02 * low) << "t = " << t;
      }
    }
  }
  EXPECT_LT(max_abs_integral, 0.5e6);  // no windup (20 MW x 300 s would be there otherwise)
}

// Conditional integration, every turbine saturated: each gives 4.98 MW of the 5 MW it has
// (within the 50 kW tolerance: saturated), the demand 14.97 MW is below the farm's 15 MW. The
// model expects the 4.99 MW shares, so e_I = 3 * 10 kW > 0 at every step; the clip would let
// u rise to sum c - D = 30 kW, the freeze keeps it where it was (0): asking saturated turbines
// for more gives nothing.
TEST(DispatchAntiWindup, NoIntegrationWhileEveryTurbineIsSaturated) {
  PowerDispatcher::Parameters p;
  p.rated_power_w = {10.0e6, 10.0e6, 10.0e6};
  PowerDispatcher d(p);
  for (long n = 0; n < 200; ++n) {
    PowerDispatcher::Inputs in;
    in.step = n * SimFarm::kPeriodSteps;
    in.demand_w = 14.97e6;
    for (int i = 0; i < 3; ++i) {
      in.turbines.push_back({4.98e6, 5.0e6, TurbineMode::kPowerTracking, in.step, true});
    }
    const auto out = d.step(in, 1.0);
    ASSERT_EQ(out.saturated_count, 3) << n;
    ASSERT_FALSE(out.infeasible) << n;
    if (n > 0) {
      ASSERT_TRUE(out.integrator_frozen) << n;
    }
    ASSERT_EQ(out.integral_w, 0.0) << "step " << n;
    ASSERT_NEAR(out.turbines[0].power_reference_w, 4.99e6, 1e-6) << n;
  }
}

// Conditional integration, allocation infeasible (R > H), with room under the clip. Three
// 10 MW turbines, demand 12 MW, shares by P_av = 8, 8, 5 MW (4.57, 4.57, 2.86 MW). From 200 s
// to 500 s: turbine 0 is under a thrust limit that does not bind (limited: not asked to take
// over), turbine 1's limit holds it at 1 MW (held, deficit 3.57 MW), and turbine 2, the only
// giver (headroom 2.14 MW), makes only 4 MW of the 5 MW it reports (its estimate is high in a
// lull). The model expects 5 MW of it: e_I = 1 MW - u_hat > 0 throughout, and a larger
// command cannot reach the givers. Frozen, u stays at the 16 kW it gathered before the
// allocation went infeasible; integrating, it winds up to 1 MW (the clip allows
// sum c - D = 14 - 12 = 2 MW). When the event ends at 500 s the model still expects the 1 MW
// turbine 2 did not give, and that decays with tau_m: the integral collects about
// 1 MW tau_m / T_I = 0.25 MW of it either way. Measured: frozen, u peaks at 0.28 MW and the farm
// overshoots the demand by 0.53 MW (4.4 %); wound up, u peaks at 1.05 MW and the overshoot is
// 1.02 MW (8.5 %). Bounds: u < 0.5 MW, overshoot < 6 %.
TEST(DispatchAntiWindup, NoWindupWhileTheGiversCannotCoverTheDeficit) {
  const double demand = 12.0e6, from_s = 200.0, until_s = 500.0;
  const double reported[3] = {8.0e6, 8.0e6, 5.0e6};
  PowerDispatcher::Parameters p;
  p.rated_power_w = {10.0e6, 10.0e6, 10.0e6};
  p.stale_after_steps = 3 * SimFarm::kPeriodSteps;
  PowerDispatcher d(p);
  std::vector<double> power = {demand * 8 / 21, demand * 8 / 21, demand * 5 / 21}, ref = power;
  double frozen_integral_w = std::numeric_limits<double>::quiet_NaN();
  double max_over_w = -kInf, max_integral_w = 0, drift_w = 0;
  long frozen_steps = 0;
  for (long period = 0; period <= 800; ++period) {
    const long k = period * SimFarm::kPeriodSteps;
    const double t = static_cast<double>(period);
    const bool event = t >= from_s && t < until_s;
    const double cap[3] = {kInf, event ? 1.0e6 : kInf, kInf};
    const double can[3] = {8.0e6, 8.0e6, event ? 4.0e6 : 5.0e6};  // what the wind gives
    PowerDispatcher::Inputs in;
    in.step = k;
    in.demand_w = demand;
    double farm_w = 0;
    for (int i = 0; i < 3; ++i) {
      const bool thrust = std::min(ref[i], reported[i]) > cap[i];
      in.turbines.push_back({power[i], reported[i],
                             thrust ? TurbineMode::kThrustTracking : TurbineMode::kPowerTracking, k,
                             true});
      in.thrust_limit_n.push_back(event && i < 2 ? 450.0e3 : kInf);
      farm_w += power[i];
    }
    const auto out = d.step(in, 1.0);
    if (t >= 230.0 && t < until_s) {
      ASSERT_TRUE(out.infeasible) << "t = " << t;
      ASSERT_EQ(out.saturated_count, 1) << "t = " << t;  // the held turbine only
      if (out.integrator_frozen) ++frozen_steps;
      if (std::isnan(frozen_integral_w)) frozen_integral_w = out.integral_w;
      drift_w = std::max(drift_w, std::abs(out.integral_w - frozen_integral_w));
    }
    max_integral_w = std::max(max_integral_w, out.integral_w);
    if (t >= until_s) max_over_w = std::max(max_over_w, farm_w - demand);
    if (t >= until_s + 60.0) {
      EXPECT_LT(std::abs(farm_w - demand), 0.01 * demand) << "t = " << t;
    }
    for (int i = 0; i < 3; ++i)
      ref[i] = out.turbines[static_cast<std::size_t>(i)].power_reference_w;
    for (long s = 0; s < SimFarm::kPeriodSteps; ++s) {
      for (int i = 0; i < 3; ++i) {
        const double a = 1.0 - std::exp(-SimFarm::kControlStepS / 5.0);
        power[i] += a * (std::min({ref[i], can[i], cap[i]}) - power[i]);
      }
    }
  }
  EXPECT_EQ(frozen_steps, 270);  // every step of [230 s, 500 s)
  EXPECT_EQ(drift_w, 0.0) << "the integral moved while the allocation was infeasible";
  EXPECT_LT(max_integral_w, 0.5e6);
  EXPECT_LT(max_over_w, 0.06 * demand) << "overshoot after the event: " << max_over_w << " W";
}

// A turbine's status stops (the bus keeps its last sample) and the turbine trips: after
// stale_after_steps it is lost, its reference goes to 0, and the others take over its share
// within 30 s.
TEST(DispatchLoss, StaleStatusMarksTurbineLostAndOthersTakeOver) {
  auto turbines = row5();
  turbines[2].trip_from_s = 300.0;
  turbines[2].status_frozen_from_s = 300.0;
  SimFarm farm(turbines);
  PowerDispatcher d(parameters_for(farm));  // stale after 30 control steps = 3 s
  const double demand = 0.7 * farm.available_sum_w();
  const auto log = farm.run(
      d, 600.0, [&](double, const auto&) { return demand; }, at_fraction(farm, 0.7));
  for (std::size_t k = 0; k < log.t_s.size(); ++k) {
    const double t = log.t_s[k];
    const auto& o = log.outputs[k];
    // Its last fresh status is from 299 s (step 2990): lost once k - 2990 > 30, from 303 s.
    EXPECT_EQ(o.turbines[2].lost, t > 302.0 + 1e-9) << "t = " << t;
    if (t >= 330.0) {
      EXPECT_LT(std::abs(log.farm_power_w[k] - demand), 0.02 * demand) << "t = " << t;
    }
  }
  const auto& last = log.outputs.back();
  EXPECT_LT(last.turbines[2].power_reference_w, 1.0);
  EXPECT_NEAR(last.redistributed_w, 0.7 * 5.5e6, 1.0);  // its whole share
  EXPECT_EQ(last.lost_count, 1);
  EXPECT_LT(std::abs(log.farm_power_w.back() - demand), 1e-4 * demand);
}

TEST(DispatchLoss, AliveFalseIsLostAtOnce) {
  SimFarm farm(row5());
  PowerDispatcher d(parameters_for(farm));
  std::vector<TurbineStatus> st(5);
  for (std::size_t i = 0; i < 5; ++i) st[i] = {5.0e6, 6.0e6, TurbineMode::kPowerTracking, 0, true};
  PowerDispatcher::Inputs in{0, 20.0e6, st, {}, std::nullopt};
  EXPECT_FALSE(d.step(in, 1.0).turbines[3].lost);
  in.step = 10;
  for (auto& s : in.turbines) s.step = 10;
  in.turbines[3].alive = false;
  const auto o = d.step(in, 1.0);
  EXPECT_TRUE(o.turbines[3].lost);
  EXPECT_EQ(o.lost_count, 1);
}

// One-way outage: the turbine's status stops at 300 s but it keeps following the references (which
// take its share away), and it returns at 600 s. It takes its share back bumplessly: every
// reference moves per step by at most the transfer fraction (1 - exp(-dt/T_b)) of the share moved
// (the demand and the capabilities are constant here, so nothing else moves them); an immediate
// transfer (T_b = 0) moves the whole share in one step.
TEST(DispatchLoss, ReturningTurbineTakesBackItsShareBumplessly) {
  const auto run = [](double transfer_time_constant_s) {
    auto turbines = row5();
    turbines[2].status_frozen_from_s = 300.0;
    turbines[2].status_frozen_until_s = 600.0;
    SimFarm farm(turbines);
    auto p = parameters_for(farm);
    p.transfer_time_constant_s = transfer_time_constant_s;
    PowerDispatcher d(p);
    const double demand = 0.7 * farm.available_sum_w();
    return farm.run(
        d, 900.0, [=](double, const auto&) { return demand; }, at_fraction(farm, 0.7));
  };
  const double share = 0.7 * 5.5e6;
  const double dt = 1.0, transfer = 5.0;
  const double bound = (1.0 - std::exp(-dt / transfer)) * share * 1.01;
  const RunLog bumpless = run(transfer);
  const RunLog immediate = run(0.0);
  EXPECT_LE(max_reference_jump(bumpless, 10.0, 900.0), bound);
  EXPECT_GT(max_reference_jump(immediate, 590.0, 610.0), 0.9 * share);
  // While lost its reference went to ~0 and it followed; back, it starts from its power.
  std::size_t k600 = 0;
  while (bumpless.t_s[k600] < 600.0) ++k600;
  EXPECT_FALSE(bumpless.outputs[k600].turbines[2].lost);
  EXPECT_TRUE(bumpless.outputs[k600 - 1].turbines[2].lost);
  EXPECT_NEAR(bumpless.outputs[k600].turbines[2].power_reference_w, bumpless.power_w[k600][2], 1.0);
  EXPECT_LT(bumpless.power_w[k600][2], 0.01 * share);
  const auto& last = bumpless.outputs.back();
  EXPECT_NEAR(last.turbines[2].power_reference_w, share, 1e-3 * share);
  EXPECT_NEAR(last.redistributed_w, 0.0, 1.0);
  const double demand = 0.7 * 31.0e6;
  EXPECT_LT(std::abs(bumpless.farm_power_w.back() - demand), 1e-4 * demand);
}

// Turbines saturate and recover: turbine 0 is thrust limited over [100, 700) s (2.5 MW of its
// 4.8 MW share). Turbine 1 carries 1.15 MW of that deficit (6.55 MW) when its own limit, which
// allows 6 MW, comes in over [300, 600) s: it goes into its limit and is held there at the
// reference in force (a constrained turbine gives what its limit allows), and as its power falls
// to 6 MW the rest of the deficit moves to turbines 2 and 3.
// Justified bound on any reference step: the power that changes hands is at most the deficit
// being redistributed, R_max = 4.8 - 2.5 = 2.3 MW. Per step the bumpless transfer releases at
// most (1 - exp(-dt/T_b)) of what moved at an event, and between events the deficit moves no
// faster than the constrained turbines' power, at most (1 - exp(-dt/tau)) of it per step. So
//   |ref_i[k] - ref_i[k-1]| <= [(1 - exp(-dt/T_b)) + (1 - exp(-dt/tau))] R_max = 0.83 MW
// (dt = 1 s, T_b = tau = 5 s, demand constant). An immediate transfer (T_b = 0) moves the whole
// redistributed deficit in one step when turbine 0 recovers at 700 s (turbine 1: 1.15 MW).
TEST(DispatchBumpless, SaturationAndRecoveryWithoutReferenceJumps) {
  const auto run = [](double transfer_time_constant_s) {
    std::vector<SimTurbine> t(4);
    const double avail[4] = {8.0e6, 9.0e6, 6.0e6, 3.0e6};
    for (std::size_t i = 0; i < 4; ++i) t[i].available_w = avail[i];
    t[0].thrust_cap_w = 2.5e6;
    t[0].thrust_from_s = 100.0;
    t[0].thrust_until_s = 700.0;
    t[1].thrust_cap_w = 6.0e6;
    t[1].thrust_from_s = 300.0;
    t[1].thrust_until_s = 600.0;
    SimFarm farm(t);
    auto p = parameters_for(farm);
    p.transfer_time_constant_s = transfer_time_constant_s;
    PowerDispatcher d(p);
    return farm.run(
        d, 900.0, [](double, const auto&) { return 15.6e6; }, at_fraction(farm, 0.6));
  };
  const double r_max = 4.8e6 - 2.5e6;
  const double bound = (2.0 - 2.0 * std::exp(-1.0 / 5.0)) * r_max;
  const RunLog bumpless = run(5.0);
  const RunLog immediate = run(0.0);
  EXPECT_LE(max_reference_jump(bumpless, 10.0, 900.0), bound);
  EXPECT_GT(max_reference_jump(immediate, 695.0, 705.0), 1.3 * bound);
  EXPECT_LT(relative_rms(bumpless, 60.0), 0.02);
  for (std::size_t k = 0; k < bumpless.t_s.size(); ++k) {
    const double t = bumpless.t_s[k];
    const auto& o = bumpless.outputs[k];
    if (t >= 101.0 && t < 700.0) {
      EXPECT_TRUE(o.turbines[0].thrust_limited) << "t = " << t;
    }
    if (t >= 701.0) {
      EXPECT_FALSE(o.turbines[0].thrust_limited) << "t = " << t;
    }
    if (t >= 301.0 && t < 600.0) {  // in its limit: held at the reference that took it there
      EXPECT_TRUE(o.turbines[1].limited);
      EXPECT_TRUE(o.turbines[1].held);
      EXPECT_EQ(o.turbines[1].redistributed_w, 0.0);
      EXPECT_NEAR(o.turbines[1].power_reference_w, 6.55e6, 1e3) << "t = " << t;
    }
    if (t >= 360.0 && t < 600.0) {
      EXPECT_NEAR(bumpless.power_w[k][1], 6.0e6, 0.01e6) << "t = " << t;
    }
  }
  // Everything back at its share once the limits are gone.
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(bumpless.outputs.back().turbines[i].power_reference_w,
                bumpless.outputs.back().turbines[i].share_w, 1e3);
  }
}
