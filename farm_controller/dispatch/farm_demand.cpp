#include "farm_controller/dispatch/farm_demand.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace farm::farmctl {

FarmDemand::FarmDemand(Parameters p) : p_(std::move(p)) {
  switch (p_.kind) {
    case Kind::kSignal:
      if (!p_.signal) throw std::invalid_argument("FarmDemand: kind signal needs a signal");
      break;
    case Kind::kAvailable:
      break;
    case Kind::kFractionOfAvailable:
      if (!std::isfinite(p_.base_fraction) || p_.base_fraction < 0) {
        throw std::invalid_argument("FarmDemand: base_fraction must be finite and >= 0");
      }
      if (!std::isfinite(p_.amplitude_fraction) || p_.amplitude_fraction < 0) {
        throw std::invalid_argument("FarmDemand: amplitude_fraction must be finite and >= 0");
      }
      if (!p_.regulation) {
        throw std::invalid_argument("FarmDemand: kind fraction_of_available needs r(t)");
      }
      break;
  }
}

FarmDemand::Outputs FarmDemand::step(const Inputs& in) {
  double available_w = in.available_power_w;
  const bool valid = std::isfinite(available_w) && available_w >= 0;
  if (!valid) {
    ++state_.rejected_inputs;
    available_w = 0;
  }
  if (valid && in.all_reporting && !state_.latched) {
    state_.latched = true;
    state_.available_at_start_w = available_w;
  }

  Outputs out;
  out.latched = state_.latched;
  out.available_at_start_w = state_.latched ? state_.available_at_start_w : available_w;
  double demand_w = 0;
  switch (p_.kind) {
    case Kind::kSignal:
      demand_w = p_.signal->at(in.t_s);
      break;
    case Kind::kAvailable:
      demand_w = available_w;
      break;
    case Kind::kFractionOfAvailable:
      out.regulation = p_.regulation->at(in.t_s);
      demand_w = p_.base_fraction * out.available_at_start_w +
                 p_.amplitude_fraction * out.available_at_start_w * out.regulation;
      break;
  }
  out.demand_w = std::isfinite(demand_w) ? std::max(0.0, demand_w) : 0.0;
  return out;
}

}  // namespace farm::farmctl
