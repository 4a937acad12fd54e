#pragma once
// TorqueLaw: the variable-speed generator-torque law of the baseline controller
// (Jonkman et al. 2009, NREL/TP-500-38060 sec. 7.2; the DISCON of the NREL 5 MW), on the HSS:
//
//   region 1    omega <= omega_cutin            tau = 0
//   region 1.5  omega <  omega_2                tau = s15 (omega - omega_cutin),
//                                               s15 = K omega_2^2 / (omega_2 - omega_cutin)
//   region 2    omega <  omega_tr               tau = K omega^2
//   region 2.5  omega <  omega_rt               tau = s25 (omega - omega_sync),
//                                               omega_sync = omega_rt / (1 + slip),
//                                               s25 = (P / (eta omega_rt)) / (omega_rt -
//                                               omega_sync)
//   region 3    omega >= omega_rt or pitching   tau = P / (eta omega)       (constant power)
// omega_tr is where K omega^2 meets the region 2.5 line; omega_rt = 0.99 omega_rated as in Jonkman.
// K = 1/2 rho pi R^5 Cp_max / (lambda_opt^3 N^3) holds the rotor at lambda_opt in region 2.
// The law is static and continuous in omega below region 3; the APC down-regulator inverts
// P(omega) = eta omega tau(omega) to get its speed reference from a demanded power.
#include <string>

namespace farm::control {

class TorqueLaw {
 public:
  struct Parameters {
    double region2_gain_n_m_s2 = 0;  // K, N m / (rad/s)^2, HSS
    double cut_in_generator_speed_rad_s = 0;
    double region2_generator_speed_rad_s = 0;  // omega_2, start of region 2
    double rated_generator_speed_rad_s = 0;
    double rated_speed_fraction = 0.99;  // omega_rt / omega_rated
    double slip = 0.10;                  // region 2.5 induction-generator slip
    double rated_power_w = 0;            // electrical
    double generator_efficiency = 1;
    double max_torque_n_m = 0;
  };

  explicit TorqueLaw(const Parameters& p);  // throws std::invalid_argument naming the parameter

  // Torque below region 3 (at fine pitch), clamped to the maximum.
  double below_rated(double generator_speed_rad_s) const;
  // Constant-power torque of region 3, clamped to the maximum.
  double constant_power(double generator_speed_rad_s) const;
  double torque(double generator_speed_rad_s, bool pitching) const {
    return (pitching || generator_speed_rad_s >= omega_rt_) ? constant_power(generator_speed_rad_s)
                                                            : below_rated(generator_speed_rad_s);
  }
  // Region name, for logs and outputs: 1, 1.5, 2, 2.5, 3.
  double region(double generator_speed_rad_s, bool pitching) const;

  const Parameters& parameters() const { return p_; }
  double transition_speed_rad_s() const { return omega_tr_; }
  double region3_speed_rad_s() const { return omega_rt_; }

 private:
  Parameters p_;
  double omega_rt_ = 0, omega_sync_ = 0, omega_tr_ = 0, slope15_ = 0, slope25_ = 0;
};

}  // namespace farm::control
