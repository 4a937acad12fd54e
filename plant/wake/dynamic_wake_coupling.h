#pragma once
// DynamicWakeCoupling: the steady wake model driven by delayed thrust coefficients
// (advection-delay scheme, docs/wake_models.md; Stanfel et al. 2021).
//
//   Ct_f,i:    first-order low-pass of turbine i's live Ct (time constant T_f), so that a step
//              of a set-point does not send an unphysical wake front downstream;
//   buffer_i:  Ct_f,i sampled every wake step dt_w (a ring of the emitted states);
//   tau_ij  =  max(0, x'_i - x'_j) / U_c,   U_c = f_adv U_amb   (x' streamwise, wind frame);
//   Ct_seen(i, j) = buffer_j(t - tau_ij), linear between the wake-step samples (a change arrives
//              at the first wake update after the exact delay);
//   r_i     =  U_rotor,i(Ct_seen) / U_rotor,free,i   from WakeModel::evaluate.
// The plant's wind at rotor i is the ambient (turbulent) wind times r_i, held between wake steps.
// Limitations (documented in the issue note): straight wakes at the current direction; a
// direction change moves the whole wake at once.
#include <deque>
#include <vector>

#include "plant/wake/wake_model.h"

namespace farm::plant {

struct DynamicWakeSettings {
  double wake_step_s = 1.0;
  double ct_filter_time_constant_s = 5.0;
  double advection_factor = 1.0;  // U_c / U_amb
};

class DynamicWakeCoupling {
 public:
  DynamicWakeCoupling(WakeModel model, DynamicWakeSettings settings);

  // Steady start: every buffer holds `ct` (one per turbine) for all past times.
  void initialise(double t_s, const std::vector<double>& ct);
  // Feeds each turbine's live Ct every control step of length dt_s.
  void filter_ct(int i, double ct, double dt_s);
  // Emits the filtered Cts at time t and evaluates the wakes; returns the wind ratios r_i.
  const std::vector<double>& update(double t_s, const core::AmbientConditions& ambient);

  const std::vector<double>& ratios() const { return ratios_; }
  const std::vector<double>& filtered_ct() const { return ct_filtered_; }
  const WakeSolution& last_solution() const { return last_; }
  const WakeModel& model() const { return model_; }
  const DynamicWakeSettings& settings() const { return settings_; }
  // Ct of j as i saw it at the last update.
  double ct_seen(int i, int j) const { return ct_seen_(i, j); }

 private:
  double emitted_ct(int j, double t_s) const;

  WakeModel model_;
  DynamicWakeSettings settings_;
  std::vector<double> ct_filtered_;
  std::vector<std::deque<std::pair<double, double>>> buffers_;  // (time, Ct) per turbine
  double filter_dt_s_ = 0, filter_gain_ = 0;
  Eigen::MatrixXd ct_seen_;
  std::vector<double> ratios_;
  WakeSolution last_;
};

}  // namespace farm::plant
