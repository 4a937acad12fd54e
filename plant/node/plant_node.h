#pragma once
// PlantNode: the plant's side of a farm run — wind, wakes and every turbine's dynamics — as one
// block with the lock-step interface: it publishes step k's measurements and truth, and advances
// to step k + 1 from step k's commands. The in-process runner and the farm_plant service both
// drive it, so the two compute the same numbers in the same order (bit-identical results).
//
// Step k (t_k = k dt):  outputs(k): every `wake_every` steps (k > 0) the wakes are re-evaluated
// with the delayed filtered Cts and the wind ratios updated; every turbine is measured and its
// live Ct feeds the wake filter.  advance(k, commands): the commands of step k are applied and
// the farm is integrated to t_{k+1} (CVODE, one state for the farm).
// The start is the steady state of the whole farm: the wake model's sequential solution with each
// turbine on its closed-loop trim (controller included) at its own waked wind; trims() tells each
// agent where its controller starts.
#include <memory>
#include <vector>

#include "scenario/farm_scenario.h"
#include "transport/bus.h"

namespace farm::sim {

class PlantNode {
 public:
  explicit PlantNode(const FarmScenario& scenario);
  ~PlantNode();
  PlantNode(const PlantNode&) = delete;
  PlantNode& operator=(const PlantNode&) = delete;

  std::size_t turbine_count() const;
  // One per turbine, in farm order, stamped with step 0.
  const std::vector<transport::TurbineTrim>& trims() const;

  // Step k's samples, one per turbine in farm order. Call once per step, k = 0, 1, ..., in order.
  void outputs(long k, std::vector<transport::TurbineMeasurement>& measurements,
               std::vector<transport::PlantTruth>& truths);
  // Applies step k's commands (one per turbine, farm order, already validated) and integrates to
  // step k + 1.
  void advance(long k, const std::vector<transport::TurbineCommand>& commands);

  // Solver counters for the participant report.
  void fill_report(transport::ParticipantReport& report) const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace farm::sim
