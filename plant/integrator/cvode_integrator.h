#pragma once
// CvodeIntegrator: integrates dx/dt = f(t, x) with SUNDIALS CVODE (BDF, direct dense, band or
// block-diagonal linear solver).
//
// Used between control steps: the caller holds its inputs constant (zero-order hold), calls
// `advance_to(t_next)`, then changes inputs. Inputs jump at every control step, so each advance
// restarts the multistep history (CVodeReInit) instead of integrating across the discontinuity;
// CVODE stops exactly at t_next (CVodeSetStopTime), so the result never depends on where its
// internal steps happened to fall in an earlier interval. Deterministic: same inputs, same bits.
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace farm::plant {

struct IntegratorOptions {
  double relative_tolerance = 1e-7;
  std::vector<double> absolute_tolerances;  // one per state
  double max_step_s = 0.0;                  // 0 = no limit
  long max_steps_per_advance = 20000;
  // The structure of the Jacobian df/dx, which picks CVODE's matrix and linear solver:
  // block_size > 0: exactly block-diagonal with block_size x block_size blocks (a farm of
  //   turbines uncoupled within a step); size must be a multiple of it. Our own matrix, LU
  //   solver and difference-quotient Jacobian (block_diagonal_*.h), O(size) work per step.
  // else band_half_width >= 0: banded with this half-bandwidth (SUNDIALS band), O(size) work.
  // else: dense (SUNDIALS dense), O(size^3) per factorisation.
  // Setting both block_size and band_half_width is an error (std::invalid_argument).
  int block_size = 0;
  int band_half_width = -1;
};

class CvodeIntegrator {
 public:
  using Rhs = std::function<void(double t_s, const double* x, double* xdot)>;

  // Throws std::invalid_argument on options that do not fit the size.
  CvodeIntegrator(int size, Rhs rhs, IntegratorOptions options);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  void reset(double t_s, const std::vector<double>& x);
  // Integrates from the current time to t_next_s; throws std::runtime_error on solver failure.
  void advance_to(double t_next_s);

  double time_s() const { return t_s_; }
  const std::vector<double>& state() const { return x_; }
  // Solver work counters since construction (for benchmarks and diagnostics).
  long rhs_evaluations() const;
  long internal_steps() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double t_s_ = 0.0;
  std::vector<double> x_;
};

}  // namespace farm::plant
