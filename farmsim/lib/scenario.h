#pragma once
// Scenario: one single-turbine run, read from configs/scenarios/NAME.yaml.
//
//   name: dtu10mw_step
//   turbine: ../turbines/dtu10mw.yaml          # paths relative to the scenario file
//   controller: ../controllers/dtu10mw.yaml
//   duration_s: 400
//   control_step_s: 0.05
//   output_every: 1          # write every n-th control step (default 1)
//   seed: 1                  # explicit: every random draw of the run derives from it
//   thrust_margin: 0.03      # optional: the thrust loop's margin below the limit (fraction;
//                            # default: the controller's thrust_control.thrust_margin)
//   controller_model:        # optional: the controller's own description of the turbine, where
//     turbine: PATH          #   it differs from the plant's (model mismatch): its turbine YAML
//     air_density_kg_m3: 1.2 #   (performance table, inertia, ...), the air density it assumes,
//     thrust_bias: 0.97      #   and a bias of its thrust estimate (F_hat = bias c F_model)
//   wind: <signal>           # see core/signals/signal.h and plant/inflow/wind_factory.h
//   references:              # optional; what the turbine controller is asked for
//     power_w: <signal>      # P_ref (default: the rated power, i.e. greedy operation)
//     thrust_limit_n: <signal>  # F_ref, the fore-aft thrust limit (default: none)
//
// Everything is validated at load time, before any output is written.
#include <cstdint>
#include <filesystem>
#include <string>

#include "core/signals/signal.h"
#include "core/turbine/turbine_config.h"
#include "turbine_agent/control/controller_config.h"

namespace farm::sim {

struct Scenario {
  std::string name;
  std::filesystem::path file;
  std::string text;                        // the file's bytes, for the manifest and its hash
  core::TurbineConfig turbine;             // the plant's
  core::TurbineConfig controller_turbine;  // the controller's model of it (default: the plant's)
  control::ControllerConfig controller;
  double duration_s = 0;
  double control_step_s = 0;
  long steps = 0;  // duration / control step, exactly
  int output_every = 1;
  std::uint64_t seed = 0;
  core::SignalPtr wind;
  core::SignalPtr power_reference_w;
  core::SignalPtr thrust_limit_n;  // nullptr: no limit
};

Scenario load_scenario(const std::filesystem::path& file);

}  // namespace farm::sim
