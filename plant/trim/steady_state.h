#pragma once
// Trim: the steady operating point of one turbine in a constant wind under a given control law.
//
// The control law is described by what it does in steady state (OperatingLaw), so the plant
// stays independent of any controller code:
//   below the pitch loop's set-point:  theta = theta_fine, tau_g = torque(omega_g),
//     solve  tau_a(omega_r, theta_fine, v) = N tau_g(N omega_r)                 for omega_r;
//   if that omega_g exceeds the pitch set-point omega_p (the pitch loop's integrator then
//   moves pitch until the speed sits exactly on it):  omega_g = omega_p,
//     tau_g = pitching_torque(omega_p), solve tau_a(omega_p / N, theta, v) = N tau_g  for theta.
// The tower sits at its static deflection x = F_T / k. Every derivative of the plant is then
// zero to solver precision, so a run starts without a start-up transient.
#include <array>
#include <functional>
#include <stdexcept>

#include "plant/turbine/turbine_dynamics.h"

namespace farm::plant {

struct OperatingLaw {
  double fine_pitch_rad = 0;
  double pitch_setpoint_generator_speed_rad_s = 0;
  std::function<double(double generator_speed_rad_s)> torque_n_m;           // at fine pitch
  std::function<double(double generator_speed_rad_s)> pitching_torque_n_m;  // while pitching
};

struct SteadyState {
  std::array<double, TurbineState::kSize> x{};
  TurbineInputs inputs;   // the commands that hold it there
  bool pitching = false;  // true when the pitch loop is active (above rated, or derated)
  TurbineOutputs outputs;
};

// No steady state exists under the law at that wind: below cut-in, or more power to shed than the
// pitch range (of the turbine and of its performance table) can shed.
class NoOperatingPoint : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws NoOperatingPoint when no steady state exists, std::runtime_error if the solver fails.
SteadyState trim(const TurbineDynamics& turbine, const OperatingLaw& law, double wind_m_s);

}  // namespace farm::plant
