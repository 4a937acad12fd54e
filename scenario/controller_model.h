#pragma once
// The controller's own description of the turbine it controls, where a scenario makes it differ
// from the plant's (model mismatch, as in reality): the `controller_model:` block.
//
//   controller_model:
//     turbine: PATH            # its turbine YAML (performance table, inertia, ...); default the
//     plant's air_density_kg_m3: 1.2   # the air density it assumes, in [0.5, 2.0]; default its
//     turbine's thrust_bias: 0.97        # a bias b of its thrust estimate, F_hat = b c F_model, in
//     [0.5, 1.5] turbines: [1, 3]         # farm scenarios only: the turbine ids it applies to
//     (default all)
//
// The I&I estimator, the steady maps of the feed-forward and the thrust estimate are built on
// this description; the plant keeps its own. The thrust bias multiplies the controller's
// `thrust_control.calibration`.
#include <filesystem>
#include <optional>
#include <vector>

#include "core/config/yaml_reader.h"
#include "core/turbine/turbine_config.h"

namespace farm::sim {

struct ControllerModel {
  std::optional<std::filesystem::path> turbine_file;
  std::optional<double> air_density_kg_m3;
  double thrust_bias = 1.0;
  std::vector<int> turbine_ids;  // empty: every turbine

  // The controller's turbine: `plant` with what this block replaces.
  core::TurbineConfig controller_turbine(const core::TurbineConfig& plant) const;
  bool applies_to(int turbine_id) const;
};

// Reads the block (finishes it: unknown keys are errors). `farm`: whether `turbines:` is allowed.
ControllerModel read_controller_model(const core::YamlMap& block, bool farm);

}  // namespace farm::sim
