#pragma once
// IiWindSpeedEstimator: the immersion-and-invariance rotor-effective wind-speed estimator in the
// torque-balance form with integral correction of Liu et al. 2022 (IEEE CSL 6:361, "The I&I wind
// speed estimator revisited and new results"), as the seed paper uses it (its ref. [liu2022]):
//
//   d(omega_hat)/dt = (tau_a(omega_r, v_hat, theta) - N tau_g) / J        (model rotor speed)
//   e     = omega_r - omega_hat
//   v_hat = gamma e + beta integral(e) dt                                  (beta = 0: Ortega's I&I)
//   tau_a = 1/2 rho pi R^2 v_hat^3 Cp(theta, lambda) / omega_r,  lambda = omega_r R / v_hat
//
// Discretised with forward Euler at the controller step, as in the authors' code. Linearised about
// an operating point with k_v = d(tau_a)/dv, the estimation error obeys
//   s^2 + (gamma k_v / J) s + beta k_v / J = 0,
// which is the tuning rule of the gains: gamma = 2 zeta w J / k_v, beta = w^2 J / k_v.
// Inputs are measured rotor speed [rad/s], generator torque [N m, HSS] and pitch [rad]. A
// non-finite input, a non-positive rotor speed or an estimate outside (0, max] holds the last
// estimate (counted in State::rejected_inputs).
#include <memory>

#include "core/performance/performance_surface.h"

namespace farm::control {

class IiWindSpeedEstimator {
 public:
  struct Parameters {
    double gamma_m_rad = 0;   // proportional gain [m/rad]
    double beta_m_rad_s = 0;  // integral gain [m/(rad s)]
    double rotor_radius_m = 0;
    double air_density_kg_m3 = 0;
    double drivetrain_inertia_kg_m2 = 0;  // LSS
    double gearbox_ratio = 1;
    double dt_s = 0;
    double max_wind_m_s = 50.0;
    std::shared_ptr<const core::PerformanceSurface> performance;
  };
  struct State {
    double omega_hat_rad_s = 0;
    double error_integral_rad = 0;
    double wind_m_s = 0;
    long rejected_inputs = 0;
  };
  struct Inputs {
    double rotor_speed_rad_s = 0;
    double generator_torque_n_m = 0;
    double pitch_rad = 0;
  };

  explicit IiWindSpeedEstimator(Parameters p);
  // Starts at rest at a wind estimate with the rotor at the given speed.
  void initialise(double wind_m_s, double rotor_speed_rad_s);
  double step(const Inputs& in);  // returns v_hat [m/s]

  // d(tau_a)/dv at an operating point (for tuning the gains).
  double torque_sensitivity_n_m_per_m_s(double wind_m_s, double rotor_speed_rad_s,
                                        double pitch_rad) const;
  double aero_torque_n_m(double wind_m_s, double rotor_speed_rad_s, double pitch_rad) const;

  const State& state() const { return state_; }
  const Parameters& parameters() const { return p_; }

 private:
  Parameters p_;
  double half_rho_area_;
  State state_;
};

}  // namespace farm::control
