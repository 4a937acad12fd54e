#pragma once
// OperatingPointPitchGains: the down-regulator's pitch-PI gains placed at the operating point it
// is in, by ROSCO's pole-placement rule for the pitch controller (Abbas et al. 2022, "A
// reference open-source controller for fixed and floating offshore wind turbines", WES 7),
// applied at the down-regulated point instead of on the region-3 curve.
//
// Rigid drivetrain with the tracking-mode torque tau_g = P_dem / (eta N omega_r), linearised:
//   J d(omega_r)/dt = tau_a(omega_r, theta, v) - N tau_g
//   d(d omega_r)/dt = a d(omega_r) + b d(theta)
//   a = (d tau_a / d omega_r + P_dem / (eta omega_r^2)) / J          [1/s]
//   b = (d tau_a / d theta) / J                                        [1/s^2]  (< 0)
//   tau_a = 1/2 rho pi R^2 v^3 Cp(theta, lambda) / omega_r,  lambda = omega_r R / v
// A PI on the generator-speed error, theta = K_P e + K_I int(e), e = omega_g,ref - N omega_r,
// closes
//   s^2 + (b N K_P - a) s + b N K_I = s^2 + 2 zeta w_n s + w_n^2
// so K_P = (2 zeta w_n + a) / (b N) [s], K_I = w_n^2 / (b N) [-], both negative (ROSCO's sign).
// The region-3 schedule is tuned where the pitch sensitivity is that of the rated rotor speed and
// a wind above rated; at a down-regulated point below rated wind (lower speed, lower wind) the
// same gains give a loop of much less damping, which is what the thrust loop then sees.
// Near fine pitch |b| vanishes (Cp is flat at its optimum); |b| is floored at b_floor, which
// caps the gains at those of the region-3 schedule's first point.
#include <memory>

#include "core/performance/performance_surface.h"

namespace farm::control {

class OperatingPointPitchGains {
 public:
  struct Parameters {
    double rotor_radius_m = 0;
    double air_density_kg_m3 = 0;
    double drivetrain_inertia_kg_m2 = 0;  // J, on the low-speed shaft
    double gearbox_ratio = 1;             // N
    double generator_efficiency = 1;      // eta
    double damping_ratio = 0;             // zeta of the placed speed loop
    double natural_frequency_rad_s = 0;   // w_n of the placed speed loop
    double max_kp_s = 0;                  // |K_P| cap [s], > 0
    double max_ki = 0;                    // |K_I| cap [-], > 0
    std::shared_ptr<const core::PerformanceSurface> performance;
  };
  struct Inputs {
    double wind_m_s = 0;  // rotor-effective wind (the estimate)
    double rotor_speed_rad_s = 0;
    double pitch_rad = 0;
    double demanded_power_w = 0;
  };
  struct Outputs {
    double kp_s = 0;  // <= 0
    double ki = 0;    // <= 0
    double a_per_s = 0;
    double b_per_s2 = 0;
  };

  explicit OperatingPointPitchGains(Parameters p);
  Outputs gains(const Inputs& in) const;
  const Parameters& parameters() const { return p_; }

 private:
  Parameters p_;
  double half_rho_area_;
};

}  // namespace farm::control
