#pragma once
// RotorGrid: where on a rotor the wake models sample the wind, and how the samples are averaged
// into the rotor-effective wind (the two grids of FLORIS v4: core/grid.py TurbineGrid and
// TurbineCubatureGrid, core/rotor_velocity.py average_velocity).
//
// Offsets (dy, dz) from the hub in m, for a rotor of diameter D; N = grid_points:
//  - turbine_grid (N x N): dy_p = l_p, dz_q = l_q with l = linspace(-D/4, D/4, N) (FLORIS's
//    radius ratio 0.5; the hub alone for N = 1), point k = p N + q. Rotor wind: the cubic mean
//    U = (1/N^2 sum_k u_k^3)^(1/3).
//  - turbine_cubature_grid (N = 1..6): a polar product rule for the unit disc, with points
//    (dy, dz) = (D/2) r_a (sin theta_b, -cos theta_b), theta_b = pi (b + 1/2) / N, b = 0..N-1,
//    and signed radii r_a (a = 0..N-1): +-sqrt(s) for the Gauss nodes s of integral_0^1 g(s) ds
//    (N even: N/2 Gauss-Legendre nodes; N odd: (N+1)/2 Gauss-Radau nodes with s = 0 fixed),
//    s = r^2 being the area coordinate of the disc. Weight of point k = a N + b: w_a / N with
//    w_a half the Gauss weight of s_a (the whole weight for s = 0), so sum_k w_k = 1. The rule is
//    exact for polynomials in (dy, dz) of total degree <= 2N - 1 (the radial rule integrates
//    s^m exactly for m <= N - 1, the 2N equally spaced angles every trigonometric term of degree
//    < 2N). The points and weights are those of FLORIS's tabulated coefficients (its r, t, q, A
//    and B = pi/N). Rotor wind: the weighted mean U = sum_k w_k u_k (FLORIS "simple-cubature").
// Both in FLORIS's order, so the sums round as FLORIS's do up to the order of addition.
// Sources: FLORIS v4.4 core/grid.py (TurbineCubatureGrid, which cites no paper); the polar
// product rules for the disc: Stroud, "Approximate Calculation of Multiple Integrals" (1971),
// S2 rules; Gauss-Legendre and Gauss-Radau nodes: Abramowitz & Stegun (1964) 25.4.29-31.
#include <string>
#include <vector>

namespace farm::plant::wake {

enum class RotorGridType { kTurbineGrid, kCubature };

inline constexpr int kMaxCubaturePoints = 6;  // N of turbine_cubature_grid: 1 to 6

struct RotorPoint {
  double dy_m = 0;
  double dz_m = 0;
  double weight = 0;  // sums to 1 over the rotor
};

// Parses a grid name: "turbine_grid" or "turbine_cubature_grid"; throws std::invalid_argument.
RotorGridType parse_rotor_grid(const std::string& name);

// The points of one rotor of diameter D (m). Throws std::invalid_argument on an N out of range
// (turbine_grid: N >= 1; cubature: 1 <= N <= 6).
std::vector<RotorPoint> rotor_points(RotorGridType type, int n, double diameter_m);

// Unit-disc cubature (radius 1): the same rule with D = 2.
std::vector<RotorPoint> unit_disc_cubature(int n);

}  // namespace farm::plant::wake
