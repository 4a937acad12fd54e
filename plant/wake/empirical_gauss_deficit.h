#pragma once
// Empirical Gaussian velocity deficit, empirical deflection and wake-induced mixing, as FLORIS
// v4.4 implements them (core/wake_velocity/empirical_gauss.py, core/wake_deflection/
// empirical_gauss.py, core/wake_turbulence/wake_induced_mixing.py, core/solver.py
// empirical_gauss_solver; its docs/empirical_gauss_model.md). The Gaussian wake shape is that of
// Bastankhah & Porte-Agel, J. Fluid Mech. 806:506-541 (2016), and King et al., "Control-oriented
// model for secondary effects of wake steering", Wind Energ. Sci. 6:701-714 (2021); the width,
// deflection and mixing laws are FLORIS's empirical ones (no paper of their own). Zero yaw and
// zero veer, in the wind frame (the wind blows toward +x); lengths in m, angles in rad.
//
// Source turbine i at (x_i, y_i), hub height HH, diameter D, thrust coefficient Ct (clipped to
// [1e-4, 0.9999]), rotor tilt theta (FLORIS ref_tilt of a fixed-bottom turbine, positive tilted
// back), axial induction a_i = (1 - sqrt(1 - Ct)) / 2, wake-induced mixing M_i (below):
//   sigma_y0 = sigma_0_D D,  sigma_z0 = sigma_0_D D cos(theta);
//   width at dx = x - x_i (the same law for y and z):
//     sigma(dx) = (k_0 + w_v M_i) dx + sigma_0 + sum_b (k_{b+1} - k_b) S(dx - B_b D, L D),
//     S(e, L) = 0 for e < -L/2,  e for e > L/2,  L (z^6 - 3 z^5 + 5/2 z^4), z = e/L + 1/2, between
//     (the integral of a smoothstep: the expansion rate steps from k_b to k_{b+1} over L around
//     the breakpoint B_b D; k = wake_expansion_rates, B = breakpoints_D, L = smoothing_length_D,
//     w_v = mixing_gain_velocity);
//   amplitude C = (1 - sqrt(1 - Ct cos(theta) sigma_y0 sigma_z0 / (sigma_y sigma_z))) / (8
//   sigma_0_D^2); vertical deflection (tilt; the lateral one is zero without yaw):
//     delta_z = A_z ln((dx/D - c) / (dx/D + c) + 2),  A_z = g_z D Ct theta / (1 + w_d M_i),
//     c = deflection_rate, g_z = vertical_deflection_gain_D (-1: horizontal_deflection_gain_D),
//     w_d = mixing_gain_deflection;
//   fractional deficit at a point (y, z), dx > 0.1 m, with its ground mirror (sum of squares):
//     d = sqrt(d_+^2 + d_-^2),  d_+- = C exp(-(y - y_i)^2 / (2 sigma_y^2)
//                                            - (z -+ HH - delta_z)^2 / (2 sigma_z^2)),
//     and d = 0 for dx <= 0.1 m. The deficit in m/s is d u_init(z) (free-stream based).
// Wake-induced mixing of turbine j (it widens j's own wake), in place of added turbulence:
//   M_j = sqrt((g_TI I_0)^2 + sum_i (f_ij a_i / max((x_j - x_i) / D_j, 0.1)^2)^2),
// f_ij the fraction of j's rotor points where d_i u_init > 0.05 m/s, g_TI = atmospheric_ti_gain,
// I_0 the ambient TI. FLORIS's documentation writes 1/((x_j - x_i)/D_i) and a plain sum; its
// code, which this follows, divides by the square of the distance in j's diameters and takes the
// Euclidean norm. The turbines' own TI stays the ambient TI in this model.
#include <algorithm>
#include <cmath>
#include <vector>

namespace farm::plant::wake {

struct EmpiricalGaussCoefficients {
  std::vector<double> wake_expansion_rates{0.023, 0.008};
  std::vector<double> breakpoints_d{10.0};
  double sigma_0_d = 0.28;
  double smoothing_length_d = 2.0;
  double mixing_gain_velocity = 2.0;
  double horizontal_deflection_gain_d = 3.0;
  double vertical_deflection_gain_d = -1.0;  // -1: the horizontal gain
  double deflection_rate = 22.0;
  double mixing_gain_deflection = 0.0;
  double atmospheric_ti_gain = 0.0;
};

// A point's deficit is below 1e-12 of C once its exponent exceeds this (exp(-27.6) = 1.0e-12).
inline constexpr double kEmpiricalNegligibleExponent = 27.6;
inline constexpr double kEmpiricalStart_m = 0.1;  // no wake within 0.1 m downstream of a rotor
inline constexpr double kMixingMinDistance_D = 0.1;

// The smoothed ramp S(e, L) of the width law.
inline double smoothed_ramp(double e, double length) {
  if (e > 0.5 * length) return e;
  if (e < -0.5 * length) return 0.0;
  const double z = e / length + 0.5;
  const double z2 = z * z;
  return length * (z2 * z2 * z2 - 3.0 * z2 * z2 * z + 2.5 * z2 * z2);
}

// sigma(dx) for a width sigma_0 at the rotor and the mixing-augmented first rate.
inline double empirical_width(const EmpiricalGaussCoefficients& c, double dx_m, double diameter_m,
                              double sigma0_m, double mixing) {
  double s = (c.wake_expansion_rates[0] + c.mixing_gain_velocity * mixing) * dx_m + sigma0_m;
  for (std::size_t b = 0; b < c.breakpoints_d.size(); ++b) {
    s += (c.wake_expansion_rates[b + 1] - c.wake_expansion_rates[b]) *
         smoothed_ramp(dx_m - c.breakpoints_d[b] * diameter_m, c.smoothing_length_d * diameter_m);
  }
  return s;
}

// One source turbine's wake for one (Ct, M_i): everything that does not depend on the point.
struct EmpiricalGaussSource {
  double x_m = 0, y_m = 0, hub_height_m = 0, diameter_m = 0;
  double ct = 0;
  double mixing = 0;
  double cos_tilt = 1;
  double sigma_y0_m = 0, sigma_z0_m = 0;
  double deflection_amplitude_z_m = 0;  // A_z
};

inline EmpiricalGaussSource make_empirical_gauss_source(double x_m, double y_m, double hub_height_m,
                                                        double diameter_m, double ct,
                                                        double tilt_rad, double mixing,
                                                        const EmpiricalGaussCoefficients& c) {
  EmpiricalGaussSource s;
  s.x_m = x_m;
  s.y_m = y_m;
  s.hub_height_m = hub_height_m;
  s.diameter_m = diameter_m;
  s.ct = ct;
  s.mixing = mixing;
  s.cos_tilt = std::cos(tilt_rad);
  s.sigma_y0_m = c.sigma_0_d * diameter_m;
  s.sigma_z0_m = c.sigma_0_d * diameter_m * s.cos_tilt;
  const double gain_y = c.horizontal_deflection_gain_d * diameter_m;
  const double gain_z =
      c.vertical_deflection_gain_d == -1.0 ? gain_y : c.vertical_deflection_gain_d * diameter_m;
  s.deflection_amplitude_z_m = gain_z * ct * tilt_rad / (1.0 + c.mixing_gain_deflection * mixing);
  return s;
}

// What a target at streamwise distance dx sees of the wake (all but the point's offsets).
struct EmpiricalGaussSection {
  double sigma_y_m = 0, sigma_z_m = 0;
  double amplitude = 0;  // C
  double delta_z_m = 0;  // vertical deflection of the centre
};

// false where there is no deficit (dx <= 0.1 m).
inline bool empirical_gauss_section(const EmpiricalGaussSource& s,
                                    const EmpiricalGaussCoefficients& c, double dx_m,
                                    EmpiricalGaussSection* out) {
  if (!(dx_m > kEmpiricalStart_m)) return false;
  out->sigma_y_m = empirical_width(c, dx_m, s.diameter_m, s.sigma_y0_m, s.mixing);
  out->sigma_z_m = empirical_width(c, dx_m, s.diameter_m, s.sigma_z0_m, s.mixing);
  const double r =
      1.0 - s.ct * (s.sigma_y0_m * s.sigma_z0_m) / (out->sigma_y_m * out->sigma_z_m) * s.cos_tilt;
  out->amplitude = (1.0 - std::sqrt(r)) / (8.0 * c.sigma_0_d * c.sigma_0_d);
  const double xn = dx_m / s.diameter_m;
  out->delta_z_m = s.deflection_amplitude_z_m *
                   std::log((xn - c.deflection_rate) / (xn + c.deflection_rate) + 2.0);
  return true;
}

// The mixing contribution f a_i / max(dx / D_j, 0.1)^2 of one source to one target.
inline double mixing_contribution(double overlap_fraction, double axial_induction, double dx_m,
                                  double target_diameter_m) {
  const double d = std::max(dx_m / target_diameter_m, kMixingMinDistance_D);
  return overlap_fraction * axial_induction / (d * d);
}

}  // namespace farm::plant::wake
