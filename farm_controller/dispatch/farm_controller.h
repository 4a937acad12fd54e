#pragma once
// FarmController: the farm controller's blocks composed for one dispatch step, as the service
// (or an in-process farm simulation) calls it every M control steps:
//   t        = k dt_control                                (k the integer control step)
//   avail    = PowerDispatcher::availability(k, statuses)  (sum of min(P_av,i, rated_i), active)
//   D        = FarmDemand(t, avail)                        farm_demand.h
//   F_lim    = HealthSchedule(t)                           health_schedule.h
//   outputs  = PowerDispatcher({k, D, statuses, F_lim}, M dt_control)   power_dispatcher.h
// Each turbine i then gets {power_reference_w, thrust_limit_n} of outputs.dispatch.turbines[i],
// taking effect from the step the caller stamps on them (lock-step protocol).
#include <optional>
#include <vector>

#include "farm_controller/dispatch/dispatch_config.h"
#include "farm_controller/dispatch/farm_demand.h"
#include "farm_controller/dispatch/health_schedule.h"
#include "farm_controller/dispatch/power_dispatcher.h"

namespace farm::farmctl {

class FarmController {
 public:
  struct Parameters {
    DispatchConfig config;
    std::vector<double> rated_power_w;  // per turbine, in the order of config.turbine_ids
    double control_step_s = 0;          // > 0
  };
  struct Inputs {
    long step = 0;  // k, a multiple of M (is_dispatch_step)
    std::vector<TurbineStatus> turbines;
    std::optional<double> metered_farm_power_w;
  };
  struct Outputs {
    long step = 0;
    double t_s = 0;
    FarmDemand::Outputs demand;
    HealthSchedule::Outputs health;
    PowerDispatcher::Outputs dispatch;
  };

  explicit FarmController(Parameters p);
  bool is_dispatch_step(long step) const { return step % p_.config.period_steps == 0; }
  double dispatch_period_s() const { return p_.control_step_s * p_.config.period_steps; }
  Outputs step(const Inputs& in);

  std::vector<DispatchEvent> take_events() { return dispatcher_.take_events(); }
  // PowerDispatcher::set_references_in_force.
  void set_references_in_force(const std::vector<double>& reference_w) {
    dispatcher_.set_references_in_force(reference_w);
  }
  const FarmDemand& demand() const { return demand_; }
  const HealthSchedule& health() const { return health_; }
  const PowerDispatcher& dispatcher() const { return dispatcher_; }

 private:
  Parameters p_;
  FarmDemand demand_;
  HealthSchedule health_;
  PowerDispatcher dispatcher_;
};

}  // namespace farm::farmctl
