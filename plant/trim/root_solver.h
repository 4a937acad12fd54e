#pragma once
// Scalar root finding for the trim: a grid scan brackets the root, KINSOL (SUNDIALS' Newton
// solver with line search) refines it from inside the bracket.
//
// The scan is what makes it global: Newton alone can land on the wrong branch of a Cp surface.
#include <functional>
#include <optional>

namespace farm::plant {

struct Bracket {
  double lo = 0;  // residual(lo) > 0
  double hi = 0;  // residual(hi) < 0
};

// Scans [a, b] in `points` equal steps and returns the bracket of the last sign change from
// positive to negative (a stable equilibrium of a quantity whose rate is the residual).
std::optional<Bracket> scan_for_descending_root(const std::function<double(double)>& residual,
                                                double a, double b, int points);

// Refines a root inside the bracket with KINSOL; the residual is scaled by `residual_scale`
// so the tolerance is relative. Throws std::runtime_error if KINSOL fails or leaves the bracket.
double refine_root(const std::function<double(double)>& residual, Bracket bracket,
                   double residual_scale);

}  // namespace farm::plant
