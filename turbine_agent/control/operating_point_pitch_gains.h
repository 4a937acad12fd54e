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
//
// The lags around the loop: the placement above closes the loop on the filtered generator speed
// through the pitch actuator, one control step later. With the speed filter F(s) (second order,
// w_f, zeta_f), the actuator A(s) (second order, w_a, zeta_a) and the zero-order hold e^{-s dt/2},
// the placed loop at a = 0 is
//   L(s) = (2 zeta w_n s + w_n^2) / s^2  F(s) A(s) e^{-s dt/2}
// whose phase margin falls as w_n approaches w_f (NREL 5 MW, zeta 0.7, w_n 0.6 rad/s, w_f 1.57
// rad/s: about 0 deg, the speed loop rings at 0.8 rad/s). The frequency actually placed is the
// largest w_n' <= w_n at which L keeps min_phase_margin_deg (placed_natural_frequency_rad_s);
// zeta is kept. A w_f or w_a of 0 leaves that lag out; min_phase_margin_deg 0 places w_n as given.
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
    double speed_filter_corner_rad_s = 0;         // w_f, 0: no filter in the loop
    double speed_filter_damping_ratio = 0.7;      // zeta_f
    double actuator_natural_frequency_rad_s = 0;  // w_a, 0: an ideal actuator
    double actuator_damping_ratio = 0.8;          // zeta_a
    double step_s = 0;                            // dt of the control step
    double min_phase_margin_deg = 0;              // of L(s) above, in [0, 89]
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
  // w_n' [rad/s]: the natural frequency the gains place (the configured one, lowered to keep
  // min_phase_margin_deg with the lags of the loop).
  double placed_natural_frequency_rad_s() const { return wn_rad_s_; }

  // Phase margin [deg] of L(s) above at a = 0 for a damping ratio and natural frequency; 180 when
  // |L| never crosses 1 in 1e-4 ... 1e3 rad/s.
  static double placed_phase_margin_deg(const Parameters& p, double damping_ratio,
                                        double natural_frequency_rad_s);
  // The largest w_n' <= p.natural_frequency_rad_s keeping p.min_phase_margin_deg (bisection to
  // 1e-4 relative); throws std::invalid_argument if even 1 % of w_n does not keep it.
  static double placed_natural_frequency_rad_s(const Parameters& p);

 private:
  Parameters p_;
  double half_rho_area_;
  double wn_rad_s_ = 0;
};

}  // namespace farm::control
