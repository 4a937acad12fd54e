#pragma once
// FarmPlant: N turbines integrated together in one CVODE state vector.
//
// State layout: turbine i owns x[i*kSize .. (i+1)*kSize) in TurbineState order. The wind at each
// rotor is a time signal evaluated inside the right-hand side, so turbulence is resolved between
// control steps. Commands are held constant over a step (zero-order hold, as a sampled
// controller gives them).
#include <memory>
#include <vector>

#include "core/signals/signal.h"
#include "plant/integrator/cvode_integrator.h"
#include "plant/turbine/turbine_dynamics.h"

namespace farm::plant {

class FarmPlant {
 public:
  FarmPlant(std::vector<TurbineDynamics> turbines, std::vector<core::SignalPtr> winds,
            double relative_tolerance = 1e-7);
  // With the integrator options given instead of options_for(turbines, relative_tolerance),
  // e.g. with another linear solver to compare against.
  FarmPlant(std::vector<TurbineDynamics> turbines, std::vector<core::SignalPtr> winds,
            IntegratorOptions options);

  // The options the first constructor integrates with: a block-diagonal Jacobian with one
  // TurbineState::kSize block per turbine, and per-state absolute tolerances.
  static IntegratorOptions options_for(const std::vector<TurbineDynamics>& turbines, double rtol);

  int turbine_count() const { return static_cast<int>(turbines_.size()); }
  const TurbineDynamics& turbine(int i) const { return turbines_.at(i); }

  // Sets every turbine's state at time t (e.g. from a trim) and restarts the integrator.
  void reset(double t_s, const std::vector<double>& x);
  void set_commands(int i, double pitch_command_rad, double torque_command_n_m);
  // Integrates to t_next_s with the commands held.
  void advance_to(double t_next_s);

  double time_s() const { return integrator_.time_s(); }
  const std::vector<double>& state() const { return integrator_.state(); }
  double wind_m_s(int i) const { return winds_[i]->at(time_s()); }
  TurbineOutputs outputs(int i) const;
  const CvodeIntegrator& integrator() const { return integrator_; }

 private:
  void rhs(double t, const double* x, double* xdot) const;

  std::vector<TurbineDynamics> turbines_;
  std::vector<core::SignalPtr> winds_;
  std::vector<TurbineInputs> inputs_;
  CvodeIntegrator integrator_;
};

}  // namespace farm::plant
