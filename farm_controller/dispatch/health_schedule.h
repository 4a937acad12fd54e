#pragma once
// HealthSchedule: each turbine's health state over time and the thrust limit it implies.
//
// Per turbine i, a list of states j = 0..n_i-1, each {from_s, until_s, thrust_limit_n, label}:
//   F_lim,i(t) = thrust_limit_n of state j   if from_s_j <= t < min(until_s_j, from_s_{j+1})
//              = +infinity (no limit)        otherwise (before the first state, in a gap after
//                                            an explicit until_s, or for a turbine with no states)
// e.g. healthy, then damage detected at 600 s with a 450 kN limit: {{600, inf, 450e3, "damaged"}}.
// +infinity is the turbine controller's "no limit" (turbine_controller.h), so F_lim goes out as is.
// Validated at construction (std::invalid_argument naming turbine and state): from_s finite and
// strictly increasing, until_s > from_s and <= the next state's from_s (no overlaps), every thrust
// limit > 0 (+infinity allowed, NaN not). The config loader reports the same as ConfigErrors.
// Stateless: `step` depends on t_s only.
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace farm::farmctl {

inline constexpr double kNoThrustLimit = std::numeric_limits<double>::infinity();

struct HealthState {
  double from_s = 0;
  double until_s = std::numeric_limits<double>::infinity();  // exclusive end
  double thrust_limit_n = kNoThrustLimit;
  std::string label;  // for reports only, e.g. "damaged"
};

class HealthSchedule {
 public:
  struct Parameters {
    std::vector<std::vector<HealthState>> turbines;  // [turbine index][state]
  };
  struct Inputs {
    double t_s = 0;
  };
  struct Outputs {
    std::vector<double> thrust_limit_n;  // per turbine
    std::vector<int> state_index;        // per turbine: the state in force, -1 for none
  };

  explicit HealthSchedule(Parameters p);
  Outputs step(const Inputs& in) const;

  std::size_t size() const { return p_.turbines.size(); }
  // The state in force for turbine i at t, or -1 (healthy, no limit).
  int state_index(std::size_t turbine, double t_s) const;
  double thrust_limit_n(std::size_t turbine, double t_s) const;
  const Parameters& parameters() const { return p_; }

 private:
  Parameters p_;
};

}  // namespace farm::farmctl
