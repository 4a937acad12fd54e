#pragma once
// SteadyThrustMap: the controller's model of the steady thrust of its turbine under the APC-pitch
// down-regulator, and its inverse, the demanded power that gives a thrust at a wind (the thrust
// loop's feed-forward).
//
// Steady down-regulated point at wind v and demanded power P (power_down_regulator.h):
//   omega_g = omega_ref(P),  omega_r = omega_g / N,  lambda = omega_r R / v
//   tau_g omega_g = P / eta  =>  Cp(theta, lambda) = P / (eta 1/2 rho pi R^2 v^3)   solved for
//   theta >= theta_fine (Cp falls with pitch above fine at a fixed lambda)
//   F(v, P) = c 1/2 rho pi R^2 v^2 Ct(theta, lambda)        (c: the estimator's calibration)
// Where no pitch at or above fine gives P at omega_ref(P) the rotor is greedy and
// F(v, P) = F_greedy(v), the thrust of the balance tau_a(omega_r, theta_fine, v) = N tau(N omega_r)
// under the torque law. F is tabulated on a wind grid (every 0.5 m/s) times a power grid
// (0 to P_av(v)); inverse_power_w interpolates linearly between the two neighbouring winds of
// the grid. A wind's column is computed the first time a query needs it (a run visits a few
// winds; a farm builds one map per turbine): the values do not depend on when, so results stay
// bit-identical, but a map is not to be queried from two threads at once. Units: m/s, W, N.
#include <memory>
#include <optional>
#include <vector>

#include "core/performance/performance_surface.h"
#include "turbine_agent/control/power_down_regulator.h"

namespace farm::control {

class SteadyThrustMap {
 public:
  struct Parameters {
    double rotor_radius_m = 0;
    double air_density_kg_m3 = 0;
    double generator_efficiency = 1;
    double gearbox_ratio = 1;
    double fine_pitch_rad = 0;
    double max_pitch_rad = 0;
    double calibration = 1.0;
    double min_wind_m_s = 3.0;
    double max_wind_m_s = 25.0;
    double wind_step_m_s = 0.5;
    int power_points = 48;
    std::shared_ptr<const core::PerformanceSurface> performance;
  };

  SteadyThrustMap(const Parameters& p, const PowerDownRegulator& regulator);

  // Steady thrust at (v, P) from the tables.
  double thrust_n(double wind_m_s, double demanded_power_w) const;
  // Largest demanded power whose steady thrust is at most F at wind v; +infinity where even the
  // greedy rotor stays below F; 0 where no power does.
  double inverse_power_w(double thrust_n, double wind_m_s) const;
  // Power above which the rotor is greedy at v (the grid's last power point).
  double greedy_power_w(double wind_m_s) const;

 private:
  struct Column {
    std::vector<double> power_w;   // ascending, last = greedy onset
    std::vector<double> thrust_n;  // F at those powers
    double greedy_thrust_n = 0;
  };
  double column_inverse(const Column& c, double thrust_n) const;
  const Column& column(std::size_t i) const;
  Column build_column(double wind_m_s) const;
  // The lower of the two columns around v and the weight of the upper one.
  std::pair<std::size_t, double> bracket(double wind_m_s) const;

  Parameters p_;
  PowerDownRegulator regulator_;  // a copy: the map stands alone
  std::size_t winds_ = 0;
  mutable std::vector<std::optional<Column>> columns_;
};

}  // namespace farm::control
