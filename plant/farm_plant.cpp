#include "plant/farm_plant.h"

#include <stdexcept>

namespace farm::plant {

IntegratorOptions FarmPlant::options_for(const std::vector<TurbineDynamics>& turbines,
                                         double rtol) {
  IntegratorOptions o;
  o.relative_tolerance = rtol;
  // Turbines are uncoupled within a step (the wind is an input): the Jacobian is exactly
  // block-diagonal, one block per turbine.
  o.block_size = TurbineState::kSize;
  for (const auto& t : turbines) {
    const auto& c = t.config();
    const double tau_rated = c.generator.rated_power_w / c.generator.rated_generator_speed_rad_s;
    const double x_ref = 1e6 / c.tower.stiffness_n_m();  // deflection under 1 MN
    // Absolute tolerances: a millionth of each state's working range.
    const double atol[TurbineState::kSize] = {1e-6 * c.rated_rotor_speed_rad_s(),
                                              1e-7,
                                              1e-7,
                                              1e-6 * tau_rated,
                                              1e-6 * x_ref,
                                              1e-6 * x_ref * 2.0 * 3.14159 * c.tower.frequency_hz};
    o.absolute_tolerances.insert(o.absolute_tolerances.end(), atol, atol + TurbineState::kSize);
  }
  return o;
}

FarmPlant::FarmPlant(std::vector<TurbineDynamics> turbines, std::vector<core::SignalPtr> winds,
                     double relative_tolerance)
    : FarmPlant(turbines, std::move(winds), options_for(turbines, relative_tolerance)) {}

FarmPlant::FarmPlant(std::vector<TurbineDynamics> turbines, std::vector<core::SignalPtr> winds,
                     IntegratorOptions options)
    : turbines_(std::move(turbines)),
      winds_(std::move(winds)),
      inputs_(turbines_.size()),
      integrator_(
          static_cast<int>(turbines_.size()) * TurbineState::kSize,
          [this](double t, const double* x, double* xdot) { rhs(t, x, xdot); },
          std::move(options)) {
  if (winds_.size() != turbines_.size()) {
    throw std::invalid_argument("FarmPlant: one wind signal per turbine expected");
  }
}

void FarmPlant::reset(double t_s, const std::vector<double>& x) {
  integrator_.reset(t_s, x);
}

void FarmPlant::set_commands(int i, double pitch_command_rad, double torque_command_n_m) {
  inputs_.at(i).pitch_command_rad = pitch_command_rad;
  inputs_.at(i).torque_command_n_m = torque_command_n_m;
}

void FarmPlant::rhs(double t, const double* x, double* xdot) const {
  for (std::size_t i = 0; i < turbines_.size(); ++i) {
    TurbineInputs u = inputs_[i];
    u.wind_m_s = winds_[i]->at(t);
    const std::size_t off = i * TurbineState::kSize;
    turbines_[i].derivatives(x + off, u, xdot + off);
  }
}

void FarmPlant::advance_to(double t_next_s) {
  integrator_.advance_to(t_next_s);
}

TurbineOutputs FarmPlant::outputs(int i) const {
  TurbineInputs u = inputs_.at(i);
  u.wind_m_s = wind_m_s(i);
  return turbines_[i].outputs(state().data() + i * TurbineState::kSize, u);
}

}  // namespace farm::plant
