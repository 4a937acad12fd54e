#pragma once
// PerformanceSurface: Cp, Ct and Cq as smooth functions of (pitch_rad, tsr), interpolated from a
// PerformanceTable, with their gradients.
//
// Scheme: tensor-product bicubic Hermite on every grid cell,
//
//   f(theta, lambda) = sum_{k,l=0..3} a_kl t^k u^l,   t = (theta - theta_j) / h_j,
//                                                     u = (lambda - lambda_i) / h_i,
//
// whose 16 coefficients per cell are fixed by f, df/dtheta, df/dlambda and d2f/(dtheta dlambda)
// at the 4 corners ([a] = M [F] M^T with the cubic Hermite matrix M). The node slopes are PCHIP
// (Fritsch-Carlson, as in Fritsch and Butland 1984 and scipy's PchipInterpolator): along pitch for
// each TSR row, along TSR for each pitch column; the cross derivative is the mean of PCHIP applied
// to each of those slope fields along the other axis. Why this scheme:
// - C1 everywhere (value and gradient continuous across cell edges), which the gradient-based
//   wind-speed estimator needs; bilinear has a gradient that jumps at every edge.
// - Exact at the table nodes: a node is the (t, u) = (0, 0) corner of its cell, where the value is
//   the coefficient a_00 = the table value, bit for bit.
// - No overshoot where the data turns sharply (stall, the Cp ridge): PCHIP slopes are zero at a
//   local extremum of the data and limited next to it, so along every grid line each cell stays
//   between its two node values, where a natural or not-a-knot spline rings. (Inside a cell the
//   tensor product is not strictly bounded by its corners, but it inherits the limited slopes.)
// - Local: a cell is fixed by its 4 corners (values and slopes), so its 16 coefficients are
//   precomputed and one evaluation is ~30 flops for the value (~60 with the gradient) after an
//   O(1) cell lookup (uniform grids, detected at construction) or a binary search (its cost:
//   bench/README.md, BM_PerformanceSurfaceCp).
//
// Outside the table: each argument is clamped to its axis range. The value is held at the edge
// value, the gradient along a clamped axis is zero (along the other axis it is the edge's), and
// the sample reports `inside == false`. A NaN argument gives NaN value and gradient, inside false.
// The value-only calls (cp, ct, cq) clamp the same way; use contains() or a *_sample to know.
//
// Thread safety: immutable after construction; every method is const and touches no shared state.
#include <vector>

#include "core/performance/performance_table.h"

namespace farm::core {

struct SurfaceSample {
  double value;
  double d_dpitch_per_rad;  // d(value)/d(pitch) in 1/rad
  double d_dtsr;            // d(value)/d(tsr)
  bool inside;              // false if an argument was clamped to the table range (or is NaN)
};

class PerformanceSurface {
 public:
  // Throws std::invalid_argument if the table is not a valid grid (check_performance_table).
  explicit PerformanceSurface(PerformanceTable table);

  double cp(double pitch_rad, double tsr) const;
  double ct(double pitch_rad, double tsr) const;
  double cq(double pitch_rad, double tsr) const;
  SurfaceSample cp_sample(double pitch_rad, double tsr) const;  // with gradient
  SurfaceSample ct_sample(double pitch_rad, double tsr) const;
  SurfaceSample cq_sample(double pitch_rad, double tsr) const;

  // True if both arguments are within the table range (edges included).
  bool contains(double pitch_rad, double tsr) const;
  double pitch_min_rad() const { return pitch_.lo; }
  double pitch_max_rad() const { return pitch_.hi; }
  double tsr_min() const { return tsr_.lo; }
  double tsr_max() const { return tsr_.hi; }
  const PerformanceTable& table() const { return table_; }

  // The table node of maximum Cp (its pitch and TSR), used to tune region-2 laws. A node, not the
  // interpolant's maximum, so it is a value the table's author computed.
  struct Optimum {
    double cp, pitch_rad, tsr;
  };
  Optimum cp_max() const { return cp_max_; }

 private:
  // One grid axis with its cell lookup. Cells are indexed by their origin node c = 0..n-1; the
  // last one (c = n-1) is the last real cell seen from its right end (origin x[n-1], inv_h < 0),
  // so the top edge is also a (t = 0) corner and exact.
  struct Axis {
    std::vector<double> x;
    std::vector<double> inv_h;  // signed 1 / (width) of cell c
    double lo = 0, hi = 0;
    bool uniform = false;
    double inv_step = 0;  // uniform grids: 1 / nominal spacing, for the O(1) guess
    int n() const { return static_cast<int>(x.size()); }
    // Cell c with x[c] <= v < x[c+1], or n-1 for v == hi. Requires lo <= v <= hi.
    int locate(double v) const;
  };
  struct alignas(64) Cell {
    double a[16];  // a[4 k + l] multiplies t^k u^l (t along pitch, u along TSR)
  };
  using Cells = std::vector<Cell>;  // index: tsr cell * n_pitch + pitch cell

  static Axis make_axis(const std::vector<double>& nodes);
  Cells build_cells(const Eigen::MatrixXd& f) const;
  template <bool kGradient>
  SurfaceSample evaluate(const Cells& cells, double pitch_rad, double tsr) const;

  PerformanceTable table_;
  Axis pitch_;
  Axis tsr_;
  Cells cp_cells_, ct_cells_, cq_cells_;
  Optimum cp_max_{};
};

}  // namespace farm::core
