#include "plant/wake/rotor_grid.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace farm::plant::wake {

namespace {

// Nodes s in [0, 1] and weights of the radial rule for integral_0^1 g(s) ds (s = r^2), ascending.
struct RadialRule {
  std::vector<double> s, w;
};

RadialRule radial_rule(int n) {
  switch (n) {
    case 1:  // Gauss-Radau, 1 node: the centre
      return {{0.0}, {1.0}};
    case 2:  // Gauss-Legendre, 1 node
      return {{0.5}, {1.0}};
    case 3:  // Gauss-Radau, 2 nodes (s = 0 fixed)
      return {{0.0, 2.0 / 3.0}, {0.25, 0.75}};
    case 4: {  // Gauss-Legendre, 2 nodes
      const double h = 0.5 / std::sqrt(3.0);
      return {{0.5 - h, 0.5 + h}, {0.5, 0.5}};
    }
    case 5: {  // Gauss-Radau, 3 nodes (s = 0 fixed)
      const double r6 = std::sqrt(6.0);
      return {{0.0, (6.0 - r6) / 10.0, (6.0 + r6) / 10.0},
              {1.0 / 9.0, (16.0 + r6) / 36.0, (16.0 - r6) / 36.0}};
    }
    case 6: {  // Gauss-Legendre, 3 nodes
      const double h = 0.5 * std::sqrt(0.6);
      return {{0.5 - h, 0.5, 0.5 + h}, {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0}};
    }
    default:
      throw std::invalid_argument("turbine_cubature_grid: expected 1 to " +
                                  std::to_string(kMaxCubaturePoints) + " points, got " +
                                  std::to_string(n));
  }
}

}  // namespace

RotorGridType parse_rotor_grid(const std::string& name) {
  if (name == "turbine_grid") return RotorGridType::kTurbineGrid;
  if (name == "turbine_cubature_grid") return RotorGridType::kCubature;
  throw std::invalid_argument("unknown rotor grid '" + name +
                              "' (expected turbine_grid or turbine_cubature_grid)");
}

std::vector<RotorPoint> unit_disc_cubature(int n) {
  const RadialRule rule = radial_rule(n);
  // Signed radii, ascending: the negative side (largest first), the centre, the positive side.
  std::vector<double> r, a;
  for (std::size_t k = rule.s.size(); k-- > 0;) {
    if (rule.s[k] == 0.0) continue;
    r.push_back(-std::sqrt(rule.s[k]));
    a.push_back(0.5 * rule.w[k]);
  }
  for (std::size_t k = 0; k < rule.s.size(); ++k) {
    if (rule.s[k] == 0.0) {
      r.push_back(0.0);
      a.push_back(rule.w[k]);
    } else {
      r.push_back(std::sqrt(rule.s[k]));
      a.push_back(0.5 * rule.w[k]);
    }
  }
  std::vector<RotorPoint> out;
  out.reserve(static_cast<std::size_t>(n * n));
  for (std::size_t ia = 0; ia < r.size(); ++ia) {
    for (int b = 0; b < n; ++b) {
      const double theta = std::numbers::pi * (b + 0.5) / n;
      out.push_back({r[ia] * std::sin(theta), r[ia] * -std::cos(theta), a[ia] / n});
    }
  }
  return out;
}

std::vector<RotorPoint> rotor_points(RotorGridType type, int n, double diameter_m) {
  std::vector<RotorPoint> out;
  if (type == RotorGridType::kCubature) {
    out = unit_disc_cubature(n);
    for (RotorPoint& p : out) {
      p.dy_m *= diameter_m / 2.0;
      p.dz_m *= diameter_m / 2.0;
    }
    return out;
  }
  if (n < 1) {
    throw std::invalid_argument("turbine_grid: expected at least 1 point, got " +
                                std::to_string(n));
  }
  // numpy.linspace(-D/4, D/4, n), the hub alone for n = 1 (the arithmetic of the model's own
  // offsets, so both round alike).
  std::vector<double> l(static_cast<std::size_t>(n), 0.0);
  if (n > 1) {
    const double start = -0.25 * diameter_m;
    const double stop = 0.25 * diameter_m;
    const double step = (stop - start) / static_cast<double>(n - 1);
    for (int k = 0; k < n; ++k)
      l[static_cast<std::size_t>(k)] = static_cast<double>(k) * step + start;
    l[static_cast<std::size_t>(n - 1)] = stop;
  }
  const double w = 1.0 / static_cast<double>(n * n);
  for (int p = 0; p < n; ++p) {
    for (int q = 0; q < n; ++q) {
      out.push_back({l[static_cast<std::size_t>(p)], l[static_cast<std::size_t>(q)], w});
    }
  }
  return out;
}

}  // namespace farm::plant::wake
