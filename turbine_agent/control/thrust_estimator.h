#pragma once
// ThrustEstimator: the seed paper's eq. (thrusteq), with the calibration factor of its Remark:
//
//   F_hat = c 1/2 rho pi R^2 v_hat^2 Ct(R omega_r / v_hat, theta)
//
// c (default 1) absorbs a known, constant bias of the Ct table against the real rotor (the
// authors' code uses 0.944 against their LES rotor). Inputs in SI: v_hat [m/s], omega_r [rad/s],
// theta [rad]; output in N.
#include <memory>
#include <numbers>

#include "core/performance/performance_surface.h"

namespace farm::control {

class ThrustEstimator {
 public:
  struct Parameters {
    double rotor_radius_m = 0;
    double air_density_kg_m3 = 0;
    double calibration = 1.0;
    std::shared_ptr<const core::PerformanceSurface> performance;
  };

  explicit ThrustEstimator(Parameters p)
      : p_(std::move(p)),
        half_rho_area_(0.5 * p_.air_density_kg_m3 * std::numbers::pi * p_.rotor_radius_m *
                       p_.rotor_radius_m) {}

  double thrust_n(double wind_m_s, double rotor_speed_rad_s, double pitch_rad) const {
    const double tsr = rotor_speed_rad_s * p_.rotor_radius_m / wind_m_s;
    return p_.calibration * half_rho_area_ * wind_m_s * wind_m_s *
           p_.performance->ct(pitch_rad, tsr);
  }
  const Parameters& parameters() const { return p_; }

 private:
  Parameters p_;
  double half_rho_area_;
};

}  // namespace farm::control
