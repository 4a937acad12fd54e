#pragma once
// WakeSettings: which engineering wake model a farm uses and its constants (FLORIS v4 defaults,
// ../../plant/wake/wake_model.h states the equations). Plain data read from the farm file.
#include <string>

namespace farm::core {

struct WakeSettings {
  std::string velocity_model = "gauss";     // gauss | jensen
  std::string combination_model = "sosfs";  // sosfs (sum of squares of free-stream deficits)
  std::string turbulence_model = "crespo_hernandez";
  int rotor_points = 3;  // n x n grid of rotor points, half-width D/4 (FLORIS TurbineGrid)
  // Gaussian (Bastankhah & Porte-Agel 2016, FLORIS "gauss")
  double gauss_alpha = 0.58, gauss_beta = 0.077, gauss_ka = 0.38, gauss_kb = 0.004;
  // Jensen top-hat wake expansion
  double jensen_we = 0.05;
  // Crespo-Hernandez added turbulence, FLORIS input-file defaults
  double ch_initial = 0.1, ch_constant = 0.5, ch_ai = 0.8, ch_downstream = -0.32;
};

// Ambient conditions of a farm (the farm file's `ambient`, or FLORIS `flow_field`).
struct AmbientConditions {
  double wind_speed_m_s = 0;
  double direction_deg = 270;  // meteorological: the direction the wind comes from; 270 = from west
  double turbulence_intensity = 0.06;
  double shear_exponent = 0.0;     // power law U(z) = U (z / z_ref)^alpha
  double reference_height_m = -1;  // -1: the hub height of the first turbine (FLORIS convention)
  double air_density_kg_m3 = 1.225;
};

}  // namespace farm::core
