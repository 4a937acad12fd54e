#pragma once
// Gaussian velocity deficit of one upstream turbine (Bastankhah & Porte-Agel 2016, as FLORIS v4
// "gauss" implements it, core/wake_velocity/gauss.py; docs/models.md), at
// zero yaw and zero veer, in the wind frame (the wind blows toward +x).
//
// Source turbine i at (x_i, y_i), hub height HH, diameter D, thrust coefficient Ct (clipped to
// [1e-4, 0.9999]) and local turbulence intensity I_i; s = sqrt(1 - Ct):
//   sigma_0 = (D/2) sqrt(u_R / (U + u_0)),  u_R = U Ct / (2 (1 - s)),  u_0 = U s
//             (U cancels; algebraically sigma_0 = D / (2 sqrt 2) for every Ct, but the
//             expression is kept in FLORIS's form so the rounding matches);
//   sigma_y0 = sigma_z0 = sigma_0            (cos(yaw) = cos(veer) = 1);
//   x_0     = x_i + D (1 + s) / (sqrt(2) (4 alpha I_i + 2 beta (1 - s)))   (far-wake onset);
//   near wake, x_i + 0.1 m < x < x_0 (FLORIS's own blend; the paper has no near-wake model):
//     sigma = r_dn 0.501 D sqrt(Ct/2) + r_up sigma_0,
//     r_up = (x - x_i) / (x_0 - x_i),  r_dn = (x_0 - x) / (x_0 - x_i);
//   far wake, x >= x_0:
//     sigma = k (x - x_0) + sigma_0,  k = ka I_i + kb;
//   elsewhere (x <= x_i + 0.1 m and x < x_0) there is no deficit.
//   Amplitude C = 1 - sqrt(clip(1 - Ct / (8 sigma_y sigma_z / D^2), 0, 1)),
//   fractional deficit d(y, z) = C exp(-(y - y_i)^2 / (2 sigma_y^2) - (z - HH)^2 / (2 sigma_z^2)),
// with sigma_y = sigma_z = sigma here. The deficit in m/s is d u_init(z) (free-stream based).
#include <cmath>

namespace farm::plant::wake {

struct GaussCoefficients {
  double alpha = 0.58;
  double beta = 0.077;
  double ka = 0.38;
  double kb = 0.004;
};

// One source turbine's wake, for one (Ct, I_i): everything that does not depend on the point.
struct GaussSource {
  double x_m = 0;
  double y_m = 0;
  double hub_height_m = 0;
  double x0_m = 0;             // far-wake onset
  double sigma0_m = 0;         // sigma_y0 = sigma_z0
  double sigma_rotor_m = 0;    // 0.501 D sqrt(Ct/2): the near-wake blend's width at the rotor
  double expansion = 0;        // k_y = k_z = ka I_i + kb
  double ct_d2_over_8_m2 = 0;  // Ct D^2 / 8, so that C = 1 - sqrt(1 - Ct D^2 / (8 sigma^2))
};

// Start of the region where FLORIS applies the wake (its 0.1 m guard against self-waking).
inline constexpr double kGaussNearWakeStart_m = 0.1;

inline GaussSource make_gauss_source(double x_m, double y_m, double hub_height_m, double diameter_m,
                                     double ct, double turbulence_intensity,
                                     const GaussCoefficients& c) {
  const double s = std::sqrt(1.0 - ct);
  // Velocities per unit U (U cancels in sigma_0).
  const double u_r = ct / (2.0 * (1.0 - s));
  const double u_0 = s;
  GaussSource g;
  g.x_m = x_m;
  g.y_m = y_m;
  g.hub_height_m = hub_height_m;
  g.sigma0_m = diameter_m * 0.5 * std::sqrt(u_r / (1.0 + u_0));
  g.x0_m =
      diameter_m * (1.0 + s) /
          (std::sqrt(2.0) * (4.0 * c.alpha * turbulence_intensity + 2.0 * c.beta * (1.0 - s))) +
      x_m;
  g.sigma_rotor_m = 0.501 * diameter_m * std::sqrt(ct / 2.0);
  g.expansion = c.ka * turbulence_intensity + c.kb;
  g.ct_d2_over_8_m2 = ct * diameter_m * diameter_m / 8.0;
  return g;
}

// Wake width sigma_y = sigma_z at streamwise position x; false where there is no deficit.
inline bool gauss_sigma(const GaussSource& g, double x_m, double* sigma_m) {
  if (x_m >= g.x0_m) {
    *sigma_m = g.expansion * (x_m - g.x0_m) + g.sigma0_m;
    return true;
  }
  if (x_m > g.x_m + kGaussNearWakeStart_m) {
    const double span = g.x0_m - g.x_m;
    const double ramp_up = (x_m - g.x_m) / span;
    const double ramp_down = (g.x0_m - x_m) / span;
    *sigma_m = ramp_down * g.sigma_rotor_m + ramp_up * g.sigma0_m;
    return true;
  }
  return false;
}

// Amplitude C of the fractional deficit for widths sigma_y, sigma_z.
inline double gauss_amplitude(const GaussSource& g, double sigma_y_m, double sigma_z_m) {
  const double r = 1.0 - g.ct_d2_over_8_m2 / (sigma_y_m * sigma_z_m);
  return 1.0 - std::sqrt(r < 0.0 ? 0.0 : (r > 1.0 ? 1.0 : r));
}

}  // namespace farm::plant::wake
