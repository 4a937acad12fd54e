#pragma once
// The per-turbine output channels (OpenFAST-style names with units) and how one row is made
// from the plant's outputs and the controller's, shared by single-turbine and farm runs.
#include <string>
#include <vector>

#include "plant/turbine/turbine_dynamics.h"
#include "turbine_agent/control/turbine_controller.h"

namespace farm::sim {

std::vector<std::string> turbine_channel_names(bool with_thrust_limit);

void append_turbine_row(std::vector<double>& row, double t_s, double wind_m_s,
                        const plant::TurbineOutputs& y, double tower_top_velocity_m_s,
                        const control::TurbineControllerOutputs& u, bool with_thrust_limit);

control::TurbineMeasurement measurement_of(const plant::TurbineOutputs& y);

}  // namespace farm::sim
