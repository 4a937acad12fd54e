#include "plant/integrator/cvode_integrator.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <stdexcept>

#include "plant/integrator/block_diagonal_jacobian.h"
#include "plant/integrator/block_diagonal_matrix.h"
#include "plant/integrator/block_diagonal_solver.h"

namespace farm::plant {

struct CvodeIntegrator::Impl {
  int size = 0;
  Rhs rhs;
  IntegratorOptions options;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  N_Vector abstol = nullptr;
  N_Vector ewt = nullptr;  // block-diagonal only: CVODE's error weights, for the Jacobian
  SUNMatrix jac = nullptr;
  SUNLinearSolver ls = nullptr;
  void* cvode = nullptr;
  bool initialised = false;
  long rhs_count = 0;
  long step_count = 0;

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  // Here rather than in ~CvodeIntegrator, so that a constructor that throws frees what it made.
  ~Impl() {
    if (cvode) CVodeFree(&cvode);
    if (ls) SUNLinSolFree(ls);
    if (jac) SUNMatDestroy(jac);
    if (y) N_VDestroy(y);
    if (abstol) N_VDestroy(abstol);
    if (ewt) N_VDestroy(ewt);
    if (ctx) SUNContext_Free(&ctx);
  }

  static int f(realtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<Impl*>(user);
    ++self->rhs_count;
    self->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    return 0;
  }

  // Block-diagonal only: CVODE's difference-quotient rule, one column of every block per call.
  static int dq_jacobian(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user,
                         N_Vector tmp1, N_Vector tmp2, N_Vector /*tmp3*/) {
    auto* self = static_cast<Impl*>(user);
    realtype h = 0.0;
    // The step CVODE is attempting: it updates this with every change of h (cvRescale), and
    // the farm's trajectories equal the band solver's (whose DQ Jacobian reads h inside CVODE)
    // bit for bit (plant/tests/test_cvode_integrator.cpp records it).
    if (CVodeGetCurrentStep(self->cvode, &h) < 0) return -1;
    if (CVodeGetErrWeights(self->cvode, self->ewt) < 0) return -1;
    return block_diagonal_dq_jacobian(&Impl::f, self, t, y, fy, self->ewt, h, J, {tmp2, tmp1});
  }

  void check(int flag, const char* what) const {
    if (flag < 0)
      throw std::runtime_error(std::string("CVODE ") + what + " failed, flag " +
                               std::to_string(flag));
  }
};

CvodeIntegrator::CvodeIntegrator(int size, Rhs rhs, IntegratorOptions options)
    : impl_(std::make_unique<Impl>()), x_(static_cast<std::size_t>(size), 0.0) {
  Impl& m = *impl_;
  m.size = size;
  m.rhs = std::move(rhs);
  m.options = std::move(options);
  if (static_cast<int>(m.options.absolute_tolerances.size()) != size) {
    throw std::invalid_argument("CvodeIntegrator: one absolute tolerance per state expected");
  }
  if (m.options.block_size < 0) {
    throw std::invalid_argument(
        "CvodeIntegrator: block_size must be >= 0 (0 = not block-diagonal)");
  }
  if (m.options.block_size > 0 && m.options.band_half_width >= 0) {
    throw std::invalid_argument(
        "CvodeIntegrator: block_size and band_half_width both set; choose one Jacobian structure");
  }
  if (m.options.block_size > 0 && (size < 1 || size % m.options.block_size != 0)) {
    throw std::invalid_argument("CvodeIntegrator: block_size " +
                                std::to_string(m.options.block_size) +
                                " does not divide the state size " + std::to_string(size));
  }
  m.check(SUNContext_Create(nullptr, &m.ctx), "SUNContext_Create");
  m.y = N_VNew_Serial(size, m.ctx);
  m.abstol = N_VNew_Serial(size, m.ctx);
  for (int i = 0; i < size; ++i) NV_Ith_S(m.abstol, i) = m.options.absolute_tolerances[i];
  m.cvode = CVodeCreate(CV_BDF, m.ctx);
  if (!m.cvode) throw std::runtime_error("CVodeCreate failed");
  if (m.options.block_size > 0) {
    m.ewt = N_VNew_Serial(size, m.ctx);
    N_VConst(0.0, m.ewt);
    m.jac = make_block_diagonal_matrix(size, m.options.block_size, m.ctx);
    m.ls = make_block_diagonal_solver(m.y, m.jac, m.ctx);
  } else if (m.options.band_half_width >= 0 && m.options.band_half_width < size - 1) {
    const int w = m.options.band_half_width;
    m.jac = SUNBandMatrix(size, w, w, m.ctx);
    m.ls = SUNLinSol_Band(m.y, m.jac, m.ctx);
  } else {
    m.jac = SUNDenseMatrix(size, size, m.ctx);
    m.ls = SUNLinSol_Dense(m.y, m.jac, m.ctx);
  }
}

CvodeIntegrator::~CvodeIntegrator() = default;

void CvodeIntegrator::reset(double t_s, const std::vector<double>& x) {
  if (static_cast<int>(x.size()) != impl_->size) {
    throw std::invalid_argument("CvodeIntegrator::reset: wrong state size");
  }
  t_s_ = t_s;
  x_ = x;
}

void CvodeIntegrator::advance_to(double t_next_s) {
  Impl& m = *impl_;
  if (!(t_next_s > t_s_)) return;
  for (int i = 0; i < m.size; ++i) NV_Ith_S(m.y, i) = x_[i];
  if (!m.initialised) {
    m.check(CVodeInit(m.cvode, &Impl::f, t_s_, m.y), "CVodeInit");
    m.check(CVodeSetUserData(m.cvode, &m), "CVodeSetUserData");
    m.check(CVodeSVtolerances(m.cvode, m.options.relative_tolerance, m.abstol), "tolerances");
    m.check(CVodeSetLinearSolver(m.cvode, m.ls, m.jac), "CVodeSetLinearSolver");
    if (m.options.block_size > 0)
      m.check(CVodeSetJacFn(m.cvode, &Impl::dq_jacobian), "CVodeSetJacFn");
    m.check(CVodeSetMaxNumSteps(m.cvode, m.options.max_steps_per_advance), "CVodeSetMaxNumSteps");
    if (m.options.max_step_s > 0)
      m.check(CVodeSetMaxStep(m.cvode, m.options.max_step_s), "max step");
    m.initialised = true;
  } else {
    m.check(CVodeReInit(m.cvode, t_s_, m.y), "CVodeReInit");
  }
  m.check(CVodeSetStopTime(m.cvode, t_next_s), "CVodeSetStopTime");
  realtype t_reached = t_s_;
  const int flag = CVode(m.cvode, t_next_s, m.y, &t_reached, CV_NORMAL);
  if (flag < 0) {
    throw std::runtime_error("CVODE failed between t = " + std::to_string(t_s_) + " s and " +
                             std::to_string(t_next_s) + " s (flag " + std::to_string(flag) + ")");
  }
  long steps = 0;
  CVodeGetNumSteps(m.cvode, &steps);  // counted since the last (re)initialisation
  m.step_count += steps;
  for (int i = 0; i < m.size; ++i) x_[i] = NV_Ith_S(m.y, i);
  t_s_ = t_next_s;  // CVODE stops exactly at the stop time
}

long CvodeIntegrator::rhs_evaluations() const {
  return impl_->rhs_count;
}

long CvodeIntegrator::internal_steps() const {
  return impl_->step_count;
}

}  // namespace farm::plant
