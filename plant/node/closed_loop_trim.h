#pragma once
// The closed-loop trim: the steady state of one turbine under its TurbineController at a given
// wind and references, where a run starts (the plant node's farm trim and the single-turbine
// runner both use it).
#include "plant/trim/steady_state.h"
#include "plant/turbine/turbine_dynamics.h"
#include "turbine_agent/control/baseline_controller.h"
#include "turbine_agent/control/turbine_controller.h"

namespace farm::sim {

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

}  // namespace farm::sim
