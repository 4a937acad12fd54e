#pragma once
// WakeSettings: which engineering wake model a farm uses and its constants (FLORIS v4 defaults,
// ../../plant/wake/wake_model.h states the equations; docs/wake_models.md maps every key to its
// FLORIS parameter). Plain data read from the farm file or a FLORIS input.
#include <string>
#include <vector>

namespace farm::core {

struct WakeSettings {
  std::string velocity_model = "gauss";     // gauss | jensen | empirical_gauss
  std::string combination_model = "sosfs";  // sosfs (sum of squares of free-stream deficits)
  // crespo_hernandez (gauss, jensen) | wake_induced_mixing (empirical_gauss)
  std::string turbulence_model = "crespo_hernandez";
  // turbine_grid: n x n points, half-width D/4 (FLORIS TurbineGrid), cubic-mean average;
  // turbine_cubature_grid: n = 1..6, n^2 points over the disc (FLORIS TurbineCubatureGrid)
  std::string rotor_grid = "turbine_grid";
  int rotor_points = 3;
  // Gaussian (Bastankhah & Porte-Agel 2016, FLORIS "gauss")
  double gauss_alpha = 0.58, gauss_beta = 0.077, gauss_ka = 0.38, gauss_kb = 0.004;
  // Jensen top-hat wake expansion
  double jensen_we = 0.05;
  // Crespo-Hernandez added turbulence, FLORIS input-file defaults
  double ch_initial = 0.1, ch_constant = 0.5, ch_ai = 0.8, ch_downstream = -0.32;
  // Empirical Gaussian (FLORIS "empirical_gauss" velocity and deflection), FLORIS defaults;
  // lengths in rotor diameters (_d)
  std::vector<double> emg_wake_expansion_rates{0.023, 0.008};
  std::vector<double> emg_breakpoints_d{10.0};
  double emg_sigma_0_d = 0.28;
  double emg_smoothing_length_d = 2.0;
  double emg_mixing_gain_velocity = 2.0;
  double emg_horizontal_deflection_gain_d = 3.0;
  double emg_vertical_deflection_gain_d = -1.0;  // -1: the horizontal gain
  double emg_deflection_rate = 22.0;
  double emg_mixing_gain_deflection = 0.0;
  // Wake-induced mixing (FLORIS "wake_induced_mixing")
  double wim_atmospheric_ti_gain = 0.0;
  // Rotor tilt of each turbine in farm order, deg (FLORIS ref_tilt; only the empirical
  // Gaussian uses it); a turbine beyond the list has no tilt.
  std::vector<double> rotor_tilt_deg;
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
