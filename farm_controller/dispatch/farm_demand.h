#pragma once
// FarmDemand: the farm-level power demand P_WF(t) that the dispatcher tracks.
//
// Kinds (Parameters::kind) and their equations, with t the time of the dispatch step:
//   kSignal               P_WF(t) = s(t) for any core::Signal from core::parse_signal: a constant,
//                         a schedule (steps, ramps), a CSV time series, or the grid regulation
//                         test signal scaled, s(t) = base + amplitude r(t + shift) (`type: agc`,
//                         the affine form of docs/models.md, "Farm controller").
//   kAvailable            P_WF(t) = sum_i P_av,i(t): "as much as available", the sum of the
//                         turbines' own available-power estimates (from their status; the
//                         dispatcher's `available_power_w`, each clipped to [0, rated]).
//   kFractionOfAvailable  P_WF(t) = f P_av(t0) + a P_av(t0) r(t), P_av(t0) the farm's available
//                         power at the start: the sum above at the first step at which every
//                         turbine reports (then latched and reported in Outputs; until then the
//                         current sum is used). The row scenario farm_row5_damaged_upstream:
//                         f = 0.70, a = 0.05, r the AGC test signal (docs/models.md).
// The output is never negative and never NaN: a signal value below 0 gives 0, and a non-finite or
// negative available power in the inputs counts as 0 and is counted in rejected_inputs (it does
// not latch P_av(t0)). The config loader (dispatch_config.h) rejects negative demands at load time.
//
// Block pattern (docs/architecture.md): Parameters validated at construction
// (std::invalid_argument), plain State, one pure `step`. No clock: the caller gives t_s, computed
// from the integer step.
#include "core/signals/signal.h"

namespace farm::farmctl {

class FarmDemand {
 public:
  enum class Kind { kSignal, kAvailable, kFractionOfAvailable };

  struct Parameters {
    Kind kind = Kind::kSignal;
    core::SignalPtr signal;         // kSignal: P_WF(t) in W
    double base_fraction = 0;       // kFractionOfAvailable: f >= 0
    double amplitude_fraction = 0;  // kFractionOfAvailable: a >= 0
    core::SignalPtr regulation;     // kFractionOfAvailable: r(t), normalised to [-1, 1]
  };
  struct State {
    bool latched = false;             // P_av(t0) has been taken
    double available_at_start_w = 0;  // P_av(t0), once latched
    long rejected_inputs = 0;
  };
  struct Inputs {
    double t_s = 0;
    double available_power_w = 0;  // sum over the active turbines of min(P_av,i, rated_i)
    bool all_reporting = false;    // every turbine of the farm is active (fresh, valid status)
  };
  struct Outputs {
    double demand_w = 0;
    double regulation = 0;            // r(t) for kFractionOfAvailable, else 0
    double available_at_start_w = 0;  // P_av(t0) (the current sum until latched)
    bool latched = false;
  };

  explicit FarmDemand(Parameters p);
  Outputs step(const Inputs& in);

  const Parameters& parameters() const { return p_; }
  const State& state() const { return state_; }

 private:
  Parameters p_;
  State state_;
};

}  // namespace farm::farmctl
