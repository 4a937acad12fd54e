#pragma once
// The `farm_controller:` block of a scenario: demand, health per turbine, dispatch options and
// the farm controller's period. Strict (core::YamlMap): every unknown key, wrong type or value out
// of range is a core::ConfigError naming the file and the key path
// (`farm_controller.health[0].states[1].thrust_limit_n`).
//
//   farm_controller:
//     period_steps: 20           # M >= 1: the farm controller runs every M control steps
//                                # (default 1)
//     demand: 30.0e6             # any core::parse_signal form (constant, steps, ramps, csv, agc)
//                                # in W, >= 0 and finite everywhere (checked at load, also inside
//                                # CSV files), or
//     # demand: {type: available}                    as much as available
//     # demand: {type: fraction_of_available,        f P_av(t0) + a P_av(t0) r(t)
//     #          base_fraction: 0.70, amplitude_fraction: 0.05,   # 0 <= a <= f
//     #          regulation: {type: agc, base: 0, amplitude: 1}}  # r(t); default: the AGC test
//     #                                                          # signal (core::default_agc_...)
//     dispatch:                  # optional; every key optional (defaults shown)
//       split: proportional      # or equal
//       redistribution: true     # false: each turbine keeps its share (the study's baseline)
//       integral_time_s: 20      # T_I > 0
//       response_time_constant_s: 5    # tau_m >= 0
//       transfer_time_constant_s: 5    # T_b >= 0
//       stale_after_steps: 60    # >= 0 control steps; default 3 M
//       saturation_tolerance_fraction: 0.01   # [0, 1)
//       saturation_tolerance_w: 1.0e4         # >= 0
//       limited_turbines_take_over: false     # true: thrust-limited turbines' headroom counts
//       hold_at_limit: true      # a turbine that reaches its thrust limit keeps the reference
//                                # that took it there, so it gives what its limit allows and the
//                                # healthy ones the rest; false: it keeps its share
//     health:                    # optional; at most one entry per turbine id of the farm
//       - turbine: 1
//         states:                # in time order, not overlapping
//           - {from_s: 600, thrust_limit_n: 450.0e3, label: damaged}
//           - {from_s: 1200, until_s: 1500, thrust_limit_n: none}   # none (or absent): no limit
// Equations and meanings: farm_demand.h, health_schedule.h, power_dispatcher.h.
#include <filesystem>
#include <string>
#include <vector>

#include "core/config/yaml_reader.h"
#include "farm_controller/dispatch/farm_demand.h"
#include "farm_controller/dispatch/health_schedule.h"
#include "farm_controller/dispatch/power_dispatcher.h"

namespace farm::farmctl {

struct DispatchOptions {
  Split split = Split::kProportional;
  bool redistribution = true;
  double integral_time_s = 20.0;
  double response_time_constant_s = 5.0;
  double transfer_time_constant_s = 5.0;
  long stale_after_steps = 3;
  double saturation_tolerance_fraction = 0.01;
  double saturation_tolerance_w = 10.0e3;
  bool limited_turbines_take_over = false;
  bool hold_at_limit = true;
  // What a lost turbine still gives, as a fraction of rated (PowerDispatcher::Parameters): not a
  // key of the block; real-time runs set it to the scenario's real_time.safe_power_fraction.
  double lost_power_fraction = 0.0;
};

struct DispatchConfig {
  std::filesystem::path file;
  int period_steps = 1;     // M
  std::string demand_type;  // constant, steps, ramps, csv, agc, available, fraction_of_available
  FarmDemand::Parameters demand;
  std::vector<int> turbine_ids;  // the farm's, in farm order; health is indexed like them
  HealthSchedule::Parameters health;
  DispatchOptions dispatch;
};

// Reads the keys of `block` (the `farm_controller` mapping) and rejects unknown ones.
// `turbine_ids` are the farm's turbine ids (core::FarmTurbine::id) in farm order.
DispatchConfig parse_dispatch_config(const core::YamlMap& block,
                                     const std::vector<int>& turbine_ids);

// Loads `file` and parses its top-level `farm_controller:` block (a missing block is a
// ConfigError). The other top-level keys belong to other readers and are not checked here.
DispatchConfig load_dispatch_config(const std::filesystem::path& file,
                                    const std::vector<int>& turbine_ids);

PowerDispatcher::Parameters make_dispatcher_parameters(const DispatchOptions& o,
                                                       std::vector<double> rated_power_w);

}  // namespace farm::farmctl
