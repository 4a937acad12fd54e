#include "farm_controller/dispatch/health_schedule.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace farm::farmctl {

HealthSchedule::HealthSchedule(Parameters p) : p_(std::move(p)) {
  for (std::size_t i = 0; i < p_.turbines.size(); ++i) {
    const auto& states = p_.turbines[i];
    for (std::size_t j = 0; j < states.size(); ++j) {
      const std::string where =
          "HealthSchedule: turbine " + std::to_string(i) + " state " + std::to_string(j) + ": ";
      const HealthState& s = states[j];
      if (!std::isfinite(s.from_s)) throw std::invalid_argument(where + "from_s must be finite");
      if (std::isnan(s.until_s) || !(s.until_s > s.from_s)) {
        throw std::invalid_argument(where + "until_s must be after from_s");
      }
      if (std::isnan(s.thrust_limit_n) || !(s.thrust_limit_n > 0)) {
        throw std::invalid_argument(where + "thrust limit must be > 0 N (+inf for none)");
      }
      if (j + 1 < states.size()) {
        const double next_from_s = states[j + 1].from_s;
        // An open end (until_s = +inf) ends at the next state's start; a finite one must not
        // reach past it.
        if (!(next_from_s > s.from_s) || (std::isfinite(s.until_s) && next_from_s < s.until_s)) {
          throw std::invalid_argument(where + "overlaps the next state");
        }
      }
    }
  }
}

int HealthSchedule::state_index(std::size_t turbine, double t_s) const {
  const auto& states = p_.turbines.at(turbine);
  int found = -1;
  for (std::size_t j = 0; j < states.size(); ++j) {
    if (states[j].from_s <= t_s) found = static_cast<int>(j);
  }
  if (found >= 0 && !(t_s < states[static_cast<std::size_t>(found)].until_s)) return -1;
  return found;
}

double HealthSchedule::thrust_limit_n(std::size_t turbine, double t_s) const {
  const int j = state_index(turbine, t_s);
  return j < 0 ? kNoThrustLimit : p_.turbines[turbine][static_cast<std::size_t>(j)].thrust_limit_n;
}

HealthSchedule::Outputs HealthSchedule::step(const Inputs& in) const {
  Outputs out;
  out.thrust_limit_n.resize(p_.turbines.size());
  out.state_index.resize(p_.turbines.size());
  for (std::size_t i = 0; i < p_.turbines.size(); ++i) {
    out.state_index[i] = state_index(i, in.t_s);
    out.thrust_limit_n[i] = thrust_limit_n(i, in.t_s);
  }
  return out;
}

}  // namespace farm::farmctl
