#include "plant/integrator/cvode_integrator.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <stdexcept>

namespace farm::plant {

struct CvodeIntegrator::Impl {
  int size = 0;
  Rhs rhs;
  IntegratorOptions options;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  N_Vector abstol = nullptr;
  SUNMatrix jac = nullptr;
  SUNLinearSolver ls = nullptr;
  void* cvode = nullptr;
  bool initialised = false;
  long rhs_count = 0;
  long step_count = 0;

  static int f(realtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<Impl*>(user);
    ++self->rhs_count;
    self->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    return 0;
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
  m.check(SUNContext_Create(nullptr, &m.ctx), "SUNContext_Create");
  m.y = N_VNew_Serial(size, m.ctx);
  m.abstol = N_VNew_Serial(size, m.ctx);
  for (int i = 0; i < size; ++i) NV_Ith_S(m.abstol, i) = m.options.absolute_tolerances[i];
  m.cvode = CVodeCreate(CV_BDF, m.ctx);
  if (!m.cvode) throw std::runtime_error("CVodeCreate failed");
  if (m.options.band_half_width >= 0 && m.options.band_half_width < size - 1) {
    const int w = m.options.band_half_width;
    m.jac = SUNBandMatrix(size, w, w, m.ctx);
    m.ls = SUNLinSol_Band(m.y, m.jac, m.ctx);
  } else {
    m.jac = SUNDenseMatrix(size, size, m.ctx);
    m.ls = SUNLinSol_Dense(m.y, m.jac, m.ctx);
  }
}

CvodeIntegrator::~CvodeIntegrator() {
  Impl& m = *impl_;
  if (m.cvode) CVodeFree(&m.cvode);
  if (m.ls) SUNLinSolFree(m.ls);
  if (m.jac) SUNMatDestroy(m.jac);
  if (m.y) N_VDestroy(m.y);
  if (m.abstol) N_VDestroy(m.abstol);
  if (m.ctx) SUNContext_Free(&m.ctx);
}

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
