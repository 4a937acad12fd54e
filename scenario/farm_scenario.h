#pragma once
// FarmScenario: a multi-turbine run, read from configs/scenarios/NAME.yaml.
//
//   name: farm_row5_derate_upstream
//   farm: ../farms/row5_7d.yaml          # our farm YAML or a FLORIS input YAML
//   controller: ../controllers/dtu10mw.yaml   # every turbine, or
//   controllers: {dtu10mw: ../controllers/dtu10mw.yaml, ...}   # one per turbine type name
//   duration_s: 900
//   control_step_s: 0.05
//   output_every: 2
//   seed: 1
//   wake_dynamics: {wake_step_s: 1.0, ct_filter_time_constant_s: 5.0, advection_factor: 1.0}
//   wind:                                # optional; default: the farm's ambient, uniform
//     speed_m_s: <signal>                # or {type: turbulent, turbulence_intensity: TI}
//     direction_deg: <signal>
//   references:                          # optional; default: every turbine greedy, no limit
//     default: {power_w: <signal>, thrust_limit_n: <signal>, thrust_limit_from_s: T}
//     turbines:
//       - {id: 1, power_w: <signal>, thrust_limit_n: <signal>, thrust_limit_from_s: 600}
//   farm_controller: {...}               # optional; farm_controller/dispatch/dispatch_config.h
//   controller_model: {...}              # optional; the controllers' own turbine description
//                                        # (scenario/controller_model.h), for `turbines: [ids]`
//   real_time:                           # optional; the fault model of `farmsim run --real-time`
//     agent_hold_time_s: 1.0             # plant: commands missing this long -> local safe mode
//     safe_power_fraction: 0.5           # safe mode P_ref = min(last P_dem, fraction * rated)
//     start_lead_s: 2.0                  # step 0 begins this long after the Start
//     recorder_grace_s: 1.0              # the recorder closes a step this long after its end
// A thrust limit with `thrust_limit_from_s: T` is no limit before T.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/farm/farm_config.h"
#include "core/signals/signal.h"
#include "farm_controller/dispatch/dispatch_config.h"
#include "plant/wake/dynamic_wake_coupling.h"
#include "turbine_agent/control/controller_config.h"

namespace farm::sim {

struct TurbineReferenceSignals {
  core::SignalPtr power_w;         // never null
  core::SignalPtr thrust_limit_n;  // null: no limit
  double thrust_limit_from_s = 0;
  long thrust_limit_from_step = 0;  // the same as a control step index, for exact comparisons
};

// Real-time mode's fault model (docs/protocol.md, "Real time"). Lock-step runs ignore it.
struct RealTimeSettings {
  // The plant holds a turbine's last command while its agent is late; after this long without
  // one the turbine falls back to its own local controller (a turbine whose farm link drops).
  double agent_hold_time_s = 1.0;
  // The local controller's safe derating: P_ref = min(last P_dem, safe_power_fraction P_rated),
  // with the thrust limit last in force. The farm controller expects that much of a lost turbine.
  double safe_power_fraction = 0.5;
  double start_lead_s = 2.0;      // the Start announces step 0 this long ahead (discovery margin)
  double recorder_grace_s = 1.0;  // after a step's end; what has not come by then is a gap
};

struct FarmScenario {
  std::string name;
  std::filesystem::path file;
  std::string text;
  core::FarmConfig farm;
  std::vector<control::ControllerConfig> controllers;  // one per turbine
  // The controllers' own description of each turbine (default: the plant's, its type's dynamics;
  // `controller_model:` makes them differ: model mismatch). One per turbine.
  std::vector<core::TurbineConfig> controller_turbines;
  double duration_s = 0;
  double control_step_s = 0;
  long steps = 0;
  int output_every = 1;
  std::uint64_t seed = 0;
  plant::DynamicWakeSettings wake_dynamics;
  int wake_every = 20;             // control steps per wake step
  core::SignalPtr wind_speed_m_s;  // the ambient mean speed (drives the wakes)
  core::SignalPtr wind_direction_deg;
  bool turbulent = false;
  double turbulence_intensity = 0;
  double turbulence_length_scale_m = 340.2;
  std::vector<TurbineReferenceSignals> references;  // one per turbine
  // The farm controller (`farm_controller:` block): when given, it sets every turbine's power
  // reference and thrust limit every M control steps, in place of `references`.
  std::optional<farmctl::DispatchConfig> farm_controller;
  RealTimeSettings real_time;
};

FarmScenario load_farm_scenario(const std::filesystem::path& file);
// True if the scenario file describes a farm (has a `farm:` key).
bool is_farm_scenario(const std::filesystem::path& file);

}  // namespace farm::sim
