#pragma once
// `farmsim study wake-models FARM.yaml`: the row power of a farm along its main direction for
// every wake model and rotor grid, averaged over the uncertainty of the wind direction: what a
// user looks at to choose a model.
//
// For each (model, grid): the steady farm (evaluate_steady_farm) at directions
// theta_k = theta_0 + k dtheta, |k dtheta| <= 3 sigma, with weights
//   w_k = exp(-(k dtheta)^2 / (2 sigma^2)) / sum_k exp(...)       (a Gaussian of sigma, deg),
// P_i = sum_k w_k P_i(theta_k) per turbine. Rows: the turbines grouped by their distance along
// theta_0 (downwind coordinate x' = -(x sin(theta_0) + y cos(theta_0)), the wind coming from
// theta_0; turbines within half a rotor diameter of a row's first turbine are in that row); row
// power = the mean P_i of its turbines, and its ratio to the first row's. sigma = 0 runs theta_0
// alone.
#include <filesystem>
#include <string>
#include <vector>

#include "core/farm/farm_config.h"

namespace farm::sim {

struct WakeModelChoice {
  std::string velocity_model;  // gauss | jensen | empirical_gauss
  std::string rotor_grid;      // turbine_grid | turbine_cubature_grid
  int rotor_points = 3;
  std::string label() const;  // e.g. "empirical_gauss cubature 4"
};

// The study's set: gauss, jensen and empirical_gauss, each on a 3 x 3 and 5 x 5 turbine grid and
// on 2-, 4- and 6-point cubature grids.
std::vector<WakeModelChoice> default_wake_model_choices();

struct WakeModelStudyOptions {
  double direction_deg = -1;         // theta_0; < 0: the farm file's direction
  double wind_speed_m_s = -1;        // < 0: the farm file's
  double turbulence_intensity = -1;  // < 0: the farm file's
  double sigma_deg = 5.0;            // direction uncertainty (standard deviation)
  double direction_step_deg = 1.0;
};

struct RowPower {
  std::string model, grid;
  int rotor_points = 0;
  int row = 0;            // 1 = the most upstream
  double downwind_m = 0;  // the row's first turbine, from the first row
  int turbines = 0;
  double power_kW = 0;     // mean over the row's turbines
  double power_ratio = 0;  // to the first row
};

std::vector<RowPower> study_wake_models(const core::FarmConfig& farm,
                                        const std::vector<WakeModelChoice>& choices,
                                        const WakeModelStudyOptions& options);

// Writes out_dir/wake_models.csv and, with `plot`, out_dir/wake_models.png.
void write_wake_model_study(const std::vector<RowPower>& rows, const std::filesystem::path& out_dir,
                            bool plot);

// The command: loads the farm, runs the study with the default choices, writes the folder and
// prints a table of the last row's power ratio per choice. Bad input: core::ConfigError.
int wake_models_command(const std::filesystem::path& farm_file,
                        const std::filesystem::path& out_dir, const WakeModelStudyOptions& options,
                        bool plot);

}  // namespace farm::sim
