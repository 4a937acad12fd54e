#pragma once
// Steady farm evaluation (`farmsim steady`): the wake model at steady state with every turbine on
// its steady power and thrust curve, for one or many wind speeds and directions (wind roses).
//
// A turbine's curve comes from its FLORIS `power_thrust_table` when it has one (linear
// interpolation; outside the table P = 0 and Ct = 0.0001, as FLORIS), otherwise it is derived
// from our model: the trimmed steady state of the turbine under its controller's greedy schedule
// (the baseline), sampled every 0.1 m/s from 3 to 25 m/s and interpolated linearly.
#include <filesystem>
#include <string>
#include <vector>

#include "core/farm/farm_config.h"
#include "turbine_agent/control/controller_config.h"

namespace farm::sim {

struct SteadyCurve {
  std::vector<double> wind_m_s, power_w, ct;
  double power_at(double u) const;
  double ct_at(double u) const;
};

SteadyCurve steady_curve(const core::FarmTurbineType& type,
                         const control::ControllerConfig* controller);

struct SteadyRow {
  double wind_speed_m_s = 0;
  double direction_deg = 0;
  int id = 0;
  double x_m = 0, y_m = 0;
  double wind_m_s = 0;  // rotor-averaged
  double power_kW = 0;  // from the power-effective wind (WakeSolution::power_wind_m_s)
  double ct = 0;
  double turbulence_intensity = 0;
};

// A turbine type without a table takes the controller <controller_dir>/<type>.yaml (default
// folder: <farm folder>/../controllers) for its steady schedule.
std::vector<SteadyRow> evaluate_steady_farm(const core::FarmConfig& farm,
                                            const std::vector<double>& wind_speeds_m_s,
                                            const std::vector<double>& directions_deg,
                                            double turbulence_intensity, const std::string& model,
                                            const std::filesystem::path& controller_dir = {});

// Parses "U" or "start:stop:step" (stop included when the steps reach it); throws
// std::invalid_argument with the text on bad input. (`farmsim steady` drops a direction of 360,
// the same as 0, so 0:360:2 gives 180 directions.)
// A sweep is at most this many values; `farmsim steady` also bounds speeds x directions.
inline constexpr long kMaxSweepPoints = 100000;
inline constexpr long kMaxSteadyCases = 1000000;
std::vector<double> parse_sweep(const std::string& text);

}  // namespace farm::sim
