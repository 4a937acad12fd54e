#pragma once
// Jensen / Park top-hat velocity deficit of one upstream turbine (Jensen 1983, as FLORIS v4
// "jensen" implements it, core/wake_velocity/jensen.py; docs/models.md), at
// zero yaw, in the wind frame (the wind blows toward +x).
//
// Source turbine i at (x_i, y_i), hub height z_i, radius R = D/2, axial induction
// a_i = (1 - sqrt(1 - Ct_i)) / 2, wake expansion we (default 0.05); dx = x - x_i,
// dy = y - y_i, dz = z - z_i, eps = 0.001 m:
//   inside the cone, dx > eps and sqrt(dy^2 + dz^2) < we dx + R:
//     d = 2 a_i (R / (R + we dx + eps))^2
//   outside: d = 0.
// The deficit in m/s is d u_init(z) (free-stream based). Rotor points sample the top hat, so a
// partial overlap counts point by point, not as an exact area fraction.
#include <cmath>

namespace farm::plant::wake {

// FLORIS's NUM_EPS: keeps a turbine out of its own wake and the deficit finite at dx = 0.
inline constexpr double kJensenEpsilon_m = 0.001;

struct JensenSource {
  double x_m = 0;
  double y_m = 0;
  double hub_height_m = 0;
  double radius_m = 0;
  double two_a = 0;  // 2 a_i
  double expansion = 0.05;
};

inline JensenSource make_jensen_source(double x_m, double y_m, double hub_height_m,
                                       double diameter_m, double axial_induction,
                                       double expansion) {
  JensenSource j;
  j.x_m = x_m;
  j.y_m = y_m;
  j.hub_height_m = hub_height_m;
  j.radius_m = diameter_m / 2.0;
  j.two_a = 2.0 * axial_induction;
  j.expansion = expansion;
  return j;
}

// Cone radius we dx + R at streamwise distance dx (a point is inside if strictly closer).
inline double jensen_cone_radius_m(const JensenSource& j, double dx_m) {
  return j.expansion * dx_m + j.radius_m;
}

// Deficit inside the cone at streamwise distance dx > eps (the same for every point inside).
inline double jensen_inside_deficit(const JensenSource& j, double dx_m) {
  const double ratio = j.radius_m / (j.radius_m + j.expansion * dx_m + kJensenEpsilon_m);
  return j.two_a * ratio * ratio;
}

}  // namespace farm::plant::wake
