#pragma once
// In-process simulation of one turbine: trimmed plant and the paper's TurbineController.
//
// Step k (t_k = k dt, computed from the integer k so time never accumulates rounding):
//   measure the plant at t_k -> controller step with the references at t_k -> hold the
//   commands -> integrate to t_{k+1}.
// Row k of the time series is the plant at t_k with the commands computed from it.
#include <functional>

#include <nlohmann/json.hpp>

#include "farmsim/lib/scenario.h"
#include "farmsim/lib/time_series.h"
#include "plant/trim/steady_state.h"
#include "turbine_agent/control/baseline_controller.h"
#include "turbine_agent/control/turbine_controller.h"

namespace farm::sim {

struct RunResult {
  TimeSeries series;
  nlohmann::json summary;
  plant::SteadyState initial;
};

using ProgressCallback = std::function<void(long step, long total_steps)>;

// The steady behaviour of the down-regulator (greedy, i.e. the baseline, when the demanded
// power is at or above rated), for the trim.
plant::OperatingLaw operating_law(const control::PowerDownRegulator& regulator,
                                  double demanded_power_w);
plant::OperatingLaw baseline_operating_law(const control::BaselineController& controller);

// The steady state of the closed loop at t = 0: the trim at P_ref if its thrust is within the
// thrust loop's target (1 - m) F_ref, otherwise the trim at the demanded power whose thrust is
// that target (thrust is monotone in P_dem under APC-pitch, the paper's premise), with
// u = P_ref - P_dem held.
struct ClosedLoopTrim {
  plant::SteadyState state;
  double demanded_power_w = 0;
  double u_w = 0;
};
ClosedLoopTrim trim_closed_loop(const plant::TurbineDynamics& turbine,
                                const control::TurbineController& controller, double wind_m_s,
                                double power_reference_w, double thrust_limit_n);

RunResult run_scenario(const Scenario& scenario, const ProgressCallback& progress = {});

}  // namespace farm::sim
