#pragma once
// FarmControllerNode: the farm controller's computation with the lock-step interface. Two modes:
//  * scenario references (no `farm_controller:` block): it relays each turbine's power reference
//    and thrust limit from the scenario's signals (M = 1): references effective at step k + 1 are
//    the signals at t_{k+1} (step), and relayed_reference holds one for as long as the signals
//    keep its values (FarmReference::hold_steps);
//  * dispatch (`farm_controller:` block): farm demand, health schedule and redistribution
//    (farm_controller/dispatch/farm_controller.h), every M control steps: the statuses of a
//    dispatch step k (k % M == 0) give references effective from step k + 1. Before the first,
//    every turbine is greedy (rated power) under the health schedule's thrust limit at t = 0.
// Either way the references of step 0 come from initial_references() (holding 1 step), and a
// lock-step agent at step j takes the reference effective at j when j == 0 or (j - 1) % M == 0
// (Start.reference_period_steps) and the one in force no longer holds; dispatched references
// hold M steps.
#include <memory>
#include <optional>
#include <vector>

#include "scenario/farm_scenario.h"
#include "transport/bus.h"

namespace farm::farmctl {
class FarmController;
struct TurbineStatus;
}  // namespace farm::farmctl

namespace farm::sim {

class FarmControllerNode {
 public:
  // real_time: a lost turbine is expected to give its safe derating (RealTimeSettings,
  // DispatchOptions::lost_power_fraction); lock-step runs never lose one.
  explicit FarmControllerNode(const FarmScenario& scenario, bool real_time = false);
  ~FarmControllerNode();
  FarmControllerNode(const FarmControllerNode&) = delete;
  FarmControllerNode& operator=(const FarmControllerNode&) = delete;

  long reference_period_steps() const { return period_steps_; }
  bool dispatches() const { return static_cast<bool>(controller_); }
  // True if step k's statuses make references effective at k + 1 (and, when dispatching, a
  // FarmStatus for step k).
  bool steps_at(long k) const { return k % period_steps_ == 0; }

  // References effective at step 0, one per turbine in farm order.
  std::vector<transport::FarmReference> initial_references() const;

  struct StepOutput {
    std::vector<transport::FarmReference> references;  // effective k + 1, farm order
    std::optional<transport::FarmStatus> status;       // when dispatching
  };
  // Step k (steps_at(k)), with step k's statuses in farm order.
  StepOutput step(long k, const std::vector<transport::TurbineStatus>& statuses);
  // Relaying (!dispatches()): turbine i's reference effective at step `from` (>= 1), held for
  // as many steps as the scenario's signals keep both its values, bit for bit, and at most
  // `max_hold_steps` and through step `last_step` (the run's last). Its `step` is `from` - 1.
  transport::FarmReference relayed_reference(std::size_t i, long from, long max_hold_steps,
                                             long last_step) const;
  // Real time: step k with each turbine's latest status (farm order; nullopt: none yet), of
  // whatever step it came: one older than the dispatch's stale_after_steps makes that turbine
  // lost, and its share goes to the others.
  StepOutput step_latest(long k,
                         const std::vector<std::optional<transport::TurbineStatus>>& latest);

 private:
  StepOutput dispatch(long k, const std::vector<farmctl::TurbineStatus>& turbines);
  transport::FarmReference scenario_reference(std::size_t i, long k) const;

  const FarmScenario& s_;
  long period_steps_ = 1;
  std::unique_ptr<farmctl::FarmController> controller_;
  std::vector<double> rated_power_w_;
};

}  // namespace farm::sim
