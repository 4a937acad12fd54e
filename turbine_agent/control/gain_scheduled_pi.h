#pragma once
// GainScheduledPi: ROSCO's pitch PI (Controllers.f90 PIController) with gains interpolated
// over the scheduling pitch (ROSCO PC_GS_angles / PC_GS_KP / PC_GS_KI, held flat outside).
//
//   e = omega_ref - omega_f                          (ROSCO sign: gains are negative)
//   I_k = sat(I_{k-1} + dt K_I(theta_s) e, theta_min, theta_max)     (integrator anti-windup)
//   theta_c = sat(K_P(theta_s) e + I_k, theta_min, theta_max)
// The integrator is clamped to the output range, so it cannot wind up while the output is
// saturated at fine pitch below rated; `reset(theta)` makes the transfer bumpless.
#include <vector>

namespace farm::control {

class GainScheduledPi {
 public:
  struct Parameters {
    std::vector<double> schedule_pitch_rad;  // ascending
    std::vector<double> kp_s;                // rad per rad/s of HSS speed error
    std::vector<double> ki;                  // rad per rad of integrated HSS speed error
    double min_output_rad = 0;
    double max_output_rad = 0;
    double dt_s = 0;
  };
  struct State {
    double integrator_rad = 0;
  };

  explicit GainScheduledPi(Parameters p);
  // One step: speed error in rad/s, scheduling pitch in rad; returns the pitch command.
  double step(double speed_error_rad_s, double schedule_pitch_rad);
  // One step with gains given by the caller (an operating-point schedule) instead of the table.
  double step_with_gains(double speed_error_rad_s, double kp_s, double ki);
  void reset(double output_rad) { state_.integrator_rad = output_rad; }
  double kp(double pitch_rad) const { return interpolate(p_.kp_s, pitch_rad); }
  double ki(double pitch_rad) const { return interpolate(p_.ki, pitch_rad); }
  const State& state() const { return state_; }
  const Parameters& parameters() const { return p_; }

 private:
  double interpolate(const std::vector<double>& y, double x) const;
  Parameters p_;
  State state_;
};

}  // namespace farm::control
