#pragma once
// A simple simulated farm for the dispatcher's closed-loop tests, and small test helpers.
//
// Each turbine: P follows target = min(gain ref, P_av, cap(t)) with a first-order lag tau
// (exact discretisation over sub-steps of 0.1 s), where cap(t) is the power its thrust limit
// allows while it is "thrust limited" (t in [thrust_from_s, thrust_until_s)), else +inf; the
// dispatcher is told a finite thrust limit for it over that interval (as the health schedule
// would), +inf otherwise. It reports
// P, P_av (its estimate, here exact) and mode = thrust tracking while the cap binds
// (min(gain ref, P_av) > cap). A tripped turbine (from trip_from_s) produces nothing.
// The outage hooks freeze a turbine's status (the bus keeps its last sample: same step) and can
// stop it from receiving references (it keeps the last one).
// The farm runs under a PowerDispatcher (thrust limits from the turbines' intervals above) or under
// a whole FarmController (demand and thrust limits from its config; period and control step must
// be the SimFarm's).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "farm_controller/dispatch/farm_controller.h"
#include "farm_controller/dispatch/power_dispatcher.h"

namespace farm::farmctl::testing {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

struct SimTurbine {
  double rated_w = 10.0e6;
  double available_w = 6.0e6;
  double tau_s = 5.0;
  double gain = 1.0;  // P follows gain * ref (e.g. 0.96: losses the controller does not know)
  double thrust_cap_w = kInf;
  double thrust_from_s = kInf;
  double thrust_until_s = kInf;
  double trip_from_s = kInf;            // from here the turbine produces 0
  double status_frozen_from_s = kInf;   // from here its status stops updating ...
  double status_frozen_until_s = kInf;  // ... until here
  bool deaf_while_frozen = false;  // true: it receives no references while its status is frozen
  double power_w = 0;
};

struct RunLog {
  std::vector<double> t_s, demand_w, farm_power_w, redistributed_w;
  std::vector<std::vector<double>> reference_w, power_w;  // [sample][turbine]
  std::vector<PowerDispatcher::Outputs> outputs;
};

class SimFarm {
 public:
  static constexpr double kControlStepS = 0.1;
  static constexpr long kPeriodSteps = 10;  // the dispatcher runs every 1 s

  explicit SimFarm(std::vector<SimTurbine> t) : t_(std::move(t)), frozen_(t_.size()) {}

  std::vector<double> rated() const {
    std::vector<double> r;
    for (const auto& t : t_) r.push_back(t.rated_w);
    return r;
  }
  double available_sum_w() const {
    double s = 0;
    for (const auto& t : t_) s += std::min(t.available_w, t.rated_w);
    return s;
  }
  const std::vector<SimTurbine>& turbines() const { return t_; }

  double cap(const SimTurbine& t, double time_s) const {
    if (time_s >= t.trip_from_s) return 0.0;
    if (time_s >= t.thrust_from_s && time_s < t.thrust_until_s) return t.thrust_cap_w;
    return kInf;
  }
  double target(const SimTurbine& t, double ref, double time_s) const {
    return std::min({t.gain * ref, t.available_w, cap(t, time_s)});
  }

  // Runs `duration_s` of closed loop from t = 0. `demand(t, availability)` gives the demand; the
  // turbines start at `initial_power_w` (per turbine) with that reference.
  RunLog run(PowerDispatcher& d, double duration_s,
             const std::function<double(double, const PowerDispatcher::Availability&)>& demand,
             const std::vector<double>& initial_power_w) {
    const double period_s = kControlStepS * kPeriodSteps;
    return run_with(duration_s, initial_power_w, [&](long k, const std::vector<TurbineStatus>& st) {
      const double time_s = static_cast<double>(k) * kControlStepS;
      const auto a = d.availability(k, st);
      PowerDispatcher::Inputs in;
      in.step = k;
      in.demand_w = demand(time_s, a);
      in.turbines = st;
      // The health schedule's limit is in force while the turbine is thrust limited.
      for (const auto& t : t_) {
        in.thrust_limit_n.push_back(time_s >= t.thrust_from_s && time_s < t.thrust_until_s ? 450.0e3
                                                                                           : kInf);
      }
      return d.step(in, period_s);
    });
  }

  // The same under a FarmController (its demand, health schedule and dispatcher).
  RunLog run(FarmController& fc, double duration_s, const std::vector<double>& initial_power_w) {
    EXPECT_DOUBLE_EQ(fc.dispatch_period_s(), kControlStepS * kPeriodSteps);
    return run_with(duration_s, initial_power_w, [&](long k, const std::vector<TurbineStatus>& st) {
      EXPECT_TRUE(fc.is_dispatch_step(k));
      return fc.step({k, st, std::nullopt}).dispatch;
    });
  }

 private:
  // The loop: `dispatch(k, statuses)` returns the dispatcher's outputs for control step k.
  template <typename Dispatch>
  RunLog run_with(double duration_s, const std::vector<double>& initial_power_w,
                  Dispatch&& dispatch) {
    const std::size_t n = t_.size();
    std::vector<double> ref(n);
    for (std::size_t i = 0; i < n; ++i) ref[i] = t_[i].power_w = initial_power_w[i];
    RunLog log;
    const double period_s = kControlStepS * kPeriodSteps;
    const long periods = std::lround(duration_s / period_s);
    for (long p = 0; p <= periods; ++p) {
      const long k = p * kPeriodSteps;
      const double time_s = static_cast<double>(k) * kControlStepS;
      std::vector<TurbineStatus> st(n);
      for (std::size_t i = 0; i < n; ++i) {
        const SimTurbine& t = t_[i];
        const bool frozen = time_s >= t.status_frozen_from_s && time_s < t.status_frozen_until_s;
        if (frozen && frozen_[i].step >= 0) {
          st[i] = frozen_[i].status;
          continue;
        }
        st[i].power_w = t.power_w;
        st[i].available_power_w = t.available_w;
        st[i].mode =
            std::min(t.gain * ref[i], t.available_w) > cap(t, time_s) && time_s < t.trip_from_s
                ? TurbineMode::kThrustTracking
                : TurbineMode::kPowerTracking;
        st[i].step = k;
        frozen_[i] = {k, st[i]};
      }
      const PowerDispatcher::Outputs out = dispatch(k, st);

      double farm = 0;
      std::vector<double> powers(n);
      for (std::size_t i = 0; i < n; ++i) farm += powers[i] = t_[i].power_w;
      for (std::size_t i = 0; i < n; ++i) {
        const SimTurbine& t = t_[i];
        const bool frozen = time_s >= t.status_frozen_from_s && time_s < t.status_frozen_until_s;
        if (!(frozen && t.deaf_while_frozen)) ref[i] = out.turbines[i].power_reference_w;
      }
      log.t_s.push_back(time_s);
      log.demand_w.push_back(out.demand_w);
      log.farm_power_w.push_back(farm);
      log.redistributed_w.push_back(out.redistributed_w);
      log.reference_w.push_back(ref);
      log.power_w.push_back(powers);
      log.outputs.push_back(out);

      // Advance the turbines over the period with the references held.
      for (long s = 0; s < kPeriodSteps; ++s) {
        const double ts = time_s + static_cast<double>(s) * kControlStepS;
        for (std::size_t i = 0; i < n; ++i) {
          SimTurbine& t = t_[i];
          const double a_lag = 1.0 - std::exp(-kControlStepS / t.tau_s);
          t.power_w += a_lag * (target(t, ref[i], ts) - t.power_w);
        }
      }
    }
    return log;
  }

  struct Frozen {
    long step = -1;
    TurbineStatus status;
  };
  std::vector<SimTurbine> t_;
  std::vector<Frozen> frozen_;
};

// The row of farm_row5_damaged_upstream in miniature: five 10 MW turbines, the downstream ones
// waked.
inline std::vector<SimTurbine> row5() {
  std::vector<SimTurbine> t(5);
  const double avail[5] = {8.0e6, 5.0e6, 5.5e6, 6.0e6, 6.5e6};
  for (int i = 0; i < 5; ++i) t[static_cast<std::size_t>(i)].available_w = avail[i];
  return t;
}

inline PowerDispatcher::Parameters parameters_for(const SimFarm& f, bool redistribution = true) {
  PowerDispatcher::Parameters p;
  p.rated_power_w = f.rated();
  p.redistribution = redistribution;
  p.stale_after_steps = 3 * SimFarm::kPeriodSteps;
  return p;
}

// RMS of (P - D) over samples with t >= from_s, relative to the mean demand there.
inline double relative_rms(const RunLog& log, double from_s, double until_s = kInf) {
  double sq = 0, dem = 0;
  long n = 0;
  for (std::size_t k = 0; k < log.t_s.size(); ++k) {
    if (log.t_s[k] < from_s || log.t_s[k] >= until_s) continue;
    const double e = log.farm_power_w[k] - log.demand_w[k];
    sq += e * e;
    dem += log.demand_w[k];
    ++n;
  }
  return std::sqrt(sq / static_cast<double>(n)) / (dem / static_cast<double>(n));
}

// A scratch folder for the running test (tests run as separate processes, possibly in
// parallel), emptied the first time the test asks for it.
inline std::filesystem::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(FARM_BINARY_DIR) /
                                    "farm_controller_tests" /
                                    (std::string(info->test_suite_name()) + "." + info->name());
  static std::filesystem::path prepared;
  if (prepared != dir) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    prepared = dir;
  }
  return dir;
}

inline std::filesystem::path write_file(const std::filesystem::path& file,
                                        const std::string& text) {
  std::ofstream out(file);
  out << text;
  return file;
}

}  // namespace farm::farmctl::testing
