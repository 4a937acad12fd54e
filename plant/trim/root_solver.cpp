#include "plant/trim/root_solver.h"

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>

namespace farm::plant {

std::optional<Bracket> scan_for_descending_root(const std::function<double(double)>& residual,
                                                double a, double b, int points) {
  std::optional<Bracket> found;
  double x_prev = a;
  double r_prev = residual(a);
  for (int i = 1; i <= points; ++i) {
    const double x = a + (b - a) * static_cast<double>(i) / points;
    const double r = residual(x);
    if (r_prev > 0 && r <= 0) found = Bracket{x_prev, x};
    x_prev = x;
    r_prev = r;
  }
  return found;
}

namespace {
struct KinData {
  const std::function<double(double)>* residual;
  double scale;
  std::exception_ptr error;  // an exception must not unwind through SUNDIALS' C frames
};

int kin_residual(N_Vector u, N_Vector f, void* user) {
  auto* d = static_cast<KinData*>(user);
  try {
    NV_Ith_S(f, 0) = (*d->residual)(NV_Ith_S(u, 0)) / d->scale;
  } catch (...) {
    d->error = std::current_exception();
    return -1;  // unrecoverable: KINSOL returns, we rethrow after cleaning up
  }
  return std::isfinite(NV_Ith_S(f, 0)) ? 0 : 1;  // > 0: recoverable, KINSOL backtracks
}
}  // namespace

double refine_root(const std::function<double(double)>& residual, Bracket bracket,
                   double residual_scale) {
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) < 0) throw std::runtime_error("SUNContext_Create failed");
  N_Vector u = N_VNew_Serial(1, ctx);
  N_Vector scale = N_VNew_Serial(1, ctx);
  SUNMatrix jac = SUNDenseMatrix(1, 1, ctx);
  SUNLinearSolver ls = SUNLinSol_Dense(u, jac, ctx);
  void* kin = KINCreate(ctx);
  KinData data{&residual, residual_scale, nullptr};

  // Start from the secant estimate inside the bracket.
  const double r_lo = residual(bracket.lo), r_hi = residual(bracket.hi);
  NV_Ith_S(u, 0) = bracket.lo + (bracket.hi - bracket.lo) * r_lo / (r_lo - r_hi);
  N_VConst(1.0, scale);
  int flag = KINInit(kin, kin_residual, u);
  if (flag >= 0) flag = KINSetUserData(kin, &data);
  if (flag >= 0) flag = KINSetLinearSolver(kin, ls, jac);
  if (flag >= 0) flag = KINSetFuncNormTol(kin, 1e-13);
  if (flag >= 0) flag = KINSetScaledStepTol(kin, 1e-15);
  if (flag >= 0) flag = KINSetNumMaxIters(kin, 100);
  if (flag >= 0) flag = KINSol(kin, u, KIN_LINESEARCH, scale, scale);
  const double root = NV_Ith_S(u, 0);

  KINFree(&kin);
  SUNLinSolFree(ls);
  SUNMatDestroy(jac);
  N_VDestroy(scale);
  N_VDestroy(u);
  SUNContext_Free(&ctx);

  if (data.error) std::rethrow_exception(data.error);
  if (flag < 0) throw std::runtime_error("trim: KINSOL failed with flag " + std::to_string(flag));
  const double width = bracket.hi - bracket.lo;
  if (root < bracket.lo - 1e-9 * width || root > bracket.hi + 1e-9 * width) {
    throw std::runtime_error("trim: KINSOL left the bracket [" + std::to_string(bracket.lo) + ", " +
                             std::to_string(bracket.hi) + "]");
  }
  return root;
}

}  // namespace farm::plant
