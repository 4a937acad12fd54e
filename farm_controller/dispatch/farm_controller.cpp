#include "farm_controller/dispatch/farm_controller.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace farm::farmctl {

namespace {

FarmController::Parameters checked(FarmController::Parameters p) {
  if (!std::isfinite(p.control_step_s) || !(p.control_step_s > 0)) {
    throw std::invalid_argument("FarmController: control_step_s must be finite and > 0");
  }
  if (p.config.period_steps < 1) {
    throw std::invalid_argument("FarmController: period_steps must be >= 1");
  }
  if (p.rated_power_w.size() != p.config.turbine_ids.size() ||
      p.config.health.turbines.size() != p.config.turbine_ids.size()) {
    throw std::invalid_argument(
        "FarmController: " + std::to_string(p.rated_power_w.size()) + " rated powers and " +
        std::to_string(p.config.health.turbines.size()) + " health schedules for " +
        std::to_string(p.config.turbine_ids.size()) + " turbines");
  }
  return p;
}

}  // namespace

FarmController::FarmController(Parameters p)
    : p_(checked(std::move(p))),
      demand_(p_.config.demand),
      health_(p_.config.health),
      dispatcher_(make_dispatcher_parameters(p_.config.dispatch, p_.rated_power_w)) {}

FarmController::Outputs FarmController::step(const Inputs& in) {
  Outputs out;
  out.step = in.step;
  out.t_s = static_cast<double>(in.step) * p_.control_step_s;
  const PowerDispatcher::Availability a = dispatcher_.availability(in.step, in.turbines);
  out.demand = demand_.step({out.t_s, a.available_power_w, a.all_reporting});
  out.health = health_.step({out.t_s});
  PowerDispatcher::Inputs d;
  d.step = in.step;
  d.demand_w = out.demand.demand_w;
  d.turbines = in.turbines;
  d.thrust_limit_n = out.health.thrust_limit_n;
  d.metered_farm_power_w = in.metered_farm_power_w;
  out.dispatch = dispatcher_.step(d, dispatch_period_s());
  return out;
}

}  // namespace farm::farmctl
