#pragma once
// Crespo-Hernandez wake-added turbulence (Crespo & Hernandez 1996, as FLORIS v4 applies it,
// core/wake_turbulence/crespo_hernandez.py and core/solver.py::sequential_solver;
// docs/models.md).
//
// Added TI of source turbine i (diameter D, axial induction a_i) at streamwise distance
// dx = x - x_i > 0.1 m, with the AMBIENT turbulence intensity I0:
//   I_add = constant a_i^ai I0^initial (dx / D)^downstream
// (FLORIS input-file defaults 0.5, 0.8, 0.1, -0.32). It reaches turbine j scaled by the wake's
// area overlap f_ij, the fraction of j's n x n rotor points where d_i u_init > 0.05 m/s, and only
// if x_j > x_i, |y_i - y_j| < 2D and x_j - x_i <= 15D. The strongest contribution wins:
//   I_j <- max(sqrt((f_ij I_add)^2 + I0^2), I_j),   starting from I_j = I0.
#include <cmath>

namespace farm::plant::wake {

struct CrespoCoefficients {
  double constant = 0.5;
  double ai = 0.8;
  double initial = 0.1;
  double downstream = -0.32;
};

inline constexpr double kCrespoStart_m = 0.1;         // no added TI closer than this
inline constexpr double kOverlapDeficit_m_s = 0.05;   // a rotor point "is in the wake" above this
inline constexpr double kCrespoLateralReach_D = 2.0;  // |y_i - y_j| < 2 D
inline constexpr double kCrespoStreamwiseReach_D = 15.0;  // x_j - x_i <= 15 D

// The factor constant a^ai I0^initial, which does not depend on the distance; I0^initial is
// passed in because it is the same for every source of one evaluation.
inline double crespo_source_factor(const CrespoCoefficients& c, double axial_induction,
                                   double ambient_ti_pow_initial) {
  return c.constant * std::pow(axial_induction, c.ai) * ambient_ti_pow_initial;
}

// I_add at streamwise distance dx (0 within kCrespoStart_m of the source or upstream of it).
inline double crespo_added_ti(const CrespoCoefficients& c, double source_factor, double dx_m,
                              double diameter_m) {
  if (!(dx_m > kCrespoStart_m)) return 0.0;
  return source_factor * std::pow(dx_m / diameter_m, c.downstream);
}

// Whether source (x_i, y_i, D) may add turbulence at turbine (x_j, y_j) (FLORIS's masks).
inline bool crespo_in_reach(double dx_m, double dy_m, double diameter_m) {
  return dx_m > 0.0 && std::abs(dy_m) < kCrespoLateralReach_D * diameter_m &&
         dx_m <= kCrespoStreamwiseReach_D * diameter_m;
}

}  // namespace farm::plant::wake
