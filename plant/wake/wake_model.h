#pragma once
// WakeModel: steady engineering wake model of a farm, as FLORIS v4 implements it
// (docs/wake_models.md): Gaussian (Bastankhah & Porte-Agel 2016) or Jensen top-hat velocity
// deficits with Crespo-Hernandez added turbulence, or FLORIS's empirical Gaussian with
// wake-induced mixing and tilt deflection (empirical_gauss_deficit.h); sum-of-squares
// superposition of free-stream deficits; rotor-averaged wind over FLORIS's n x n turbine grid
// (cube root of the mean cube) or its cubature grid (weighted mean, rotor_grid.h); any wind
// direction (rotated into the wind frame about the layout's bounding-box centre).
//
// The thrust coefficients are an input matrix so the same model serves steady and dynamic use:
// ct_seen(i, j) is the Ct of turbine j as turbine i sees it (the dynamic plant passes each
// upstream Ct delayed by its advection time to i; steady use passes the same Ct in every row).
#include <Eigen/Dense>
#include <functional>
#include <vector>

#include "core/farm/wake_settings.h"

namespace farm::plant {

struct TurbinePlacement {
  double x_m = 0;
  double y_m = 0;
  double rotor_diameter_m = 0;
  double hub_height_m = 0;
};

struct WakeSolution {
  std::vector<double> rotor_wind_m_s;        // rotor-averaged wind at each turbine
  std::vector<double> turbulence_intensity;  // local TI at each turbine (ambient + added)
  std::vector<double> wake_induced_mixing;   // empirical Gaussian's mixing term (0 otherwise)
  // Power-effective wind: on a cubature grid the weighted cubic mean (sum_k w_k u_k^3)^(1/3),
  // which is what FLORIS's power uses for its equal-weight grids (N = 2, 4); the rotor wind
  // itself on a turbine grid.
  std::vector<double> power_wind_m_s;
  std::vector<int> order;            // turbines sorted upstream first
  std::vector<double> streamwise_m;  // x in the wind frame (for advection delays)
  std::vector<double> spanwise_m;    // y in the wind frame
};

class WakeModel {
 public:
  WakeModel(std::vector<TurbinePlacement> turbines, core::WakeSettings settings);

  // One evaluation with given Cts (ct_seen is N x N, see above).
  WakeSolution evaluate(const core::AmbientConditions& ambient,
                        const Eigen::MatrixXd& ct_seen) const;
  // Steady state with each turbine on its Ct curve Ct(i, U_rotor), solved upstream first as
  // FLORIS's sequential solver does.
  WakeSolution evaluate_steady(
      const core::AmbientConditions& ambient,
      const std::function<double(int turbine, double rotor_wind_m_s)>& ct) const;
  // Free-stream (no wake) rotor-averaged wind of turbine i, with shear.
  double free_stream_rotor_wind_m_s(const core::AmbientConditions& ambient, int i) const;

  int size() const { return static_cast<int>(turbines_.size()); }
  const std::vector<TurbinePlacement>& turbines() const { return turbines_; }
  const core::WakeSettings& settings() const { return settings_; }

 private:
  std::vector<TurbinePlacement> turbines_;
  core::WakeSettings settings_;
};

}  // namespace farm::plant
