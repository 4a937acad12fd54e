#pragma once
// PowerDownRegulator: APC-pitch power tracking (Aho et al. 2016; Kim et al. 2018; seed paper
// sec. II-D, eqs. pitchlaw and torquelaw) switched with the conventional controller.
//
//   omega_ref(P_dem) = P^-1(P_dem),  P(omega) = eta omega tau_conv(omega)   (inverse of the
//                      baseline torque law, clamped to the rated set-point)
//   greedy  = P_dem >= P_rated  or  (omega_f < omega_ref(P_dem) and theta_{k-1} < theta_fine +
//   theta_sw) greedy:    theta_c = PI_GS(omega_rated - omega_f),   tau_c = tau_conv(omega_f)
//   (baseline) tracking:  theta_c = PI_GS(LPF(omega_ref) - omega_f), tau_c = min(P_dem / (eta
//   omega_f), tau_conv(omega_f)) then rate limits on both, as in the baseline.
// The greedy test is the exact complement of the paper's tracking condition ("P_dem below rated
// and the speed above its reference or the pitch above the switch angle"). Both modes share one
// speed filter, one pitch PI integrator and the last commands, so switching is bumpless in both
// directions by construction. The min() in the torque law (the authors' code, their mode 2)
// keeps the torque from stalling the rotor when P_dem exceeds what the wind gives.
// The speed reference of the tracking mode passes a first-order low-pass filter (ROSCO's
// F_VSRefSpdCornerFreq does the same to its TSR reference): without it a step of P_dem steps
// omega_ref, the PI's proportional term kicks the pitch towards fine and the thrust overshoots
// its new steady value by more than the step itself. While greedy the filter follows the
// measured speed, so entering the tracking mode starts from where the rotor is.
// Release to greedy below rated: the pitch is still at its down-regulation angle, above
// fine + switch, which the baseline reads as "region 3" (constant rated-power torque). Until the
// pitch has come back below fine + switch (or the speed reaches region 3) after a release, the
// greedy torque is the below-rated law, so the release does not spike torque and power.
// While down-regulated, the pitch PI's gains are placed at the operating point (wind estimate,
// rotor speed, pitch, P_dem) when the config asks for it (operating_point_pitch_gains.h): the
// region-3 schedule leaves the speed loop of a down-regulated rotor below rated wind lightly
// damped (a P_dem step then rings for a minute at about 0.3 rad/s), and the thrust loop closes
// around this loop. Greedy operation keeps the schedule.
// With P_dem = +infinity this block is the baseline controller, bit for bit.
#include <limits>
#include <optional>
#include <vector>

#include "turbine_agent/control/controller_config.h"
#include "turbine_agent/control/gain_scheduled_pi.h"
#include "turbine_agent/control/low_pass_filter.h"
#include "turbine_agent/control/operating_point_pitch_gains.h"
#include "turbine_agent/control/torque_law.h"

namespace farm::control {

class PowerDownRegulator {
 public:
  struct Inputs {
    double generator_speed_rad_s = 0;
    double demanded_power_w = 0;
    // Rotor-effective wind estimate, for the operating-point pitch gains (NaN: the schedule).
    double wind_estimate_m_s = std::numeric_limits<double>::quiet_NaN();
  };
  struct Outputs {
    double pitch_command_rad = 0;
    double torque_command_n_m = 0;
    double filtered_generator_speed_rad_s = 0;
    double speed_reference_rad_s = 0;  // the pitch loop's set-point this step
    bool greedy = true;
    double region = 0;  // torque-law region (1, 1.5, 2, 2.5, 3) when greedy; 0 while down-regulated
  };
  struct State {
    double last_pitch_rad = 0;
    double last_torque_n_m = 0;
    double last_valid_speed_rad_s = 0;
    long rejected_inputs = 0;
    bool releasing = false;  // greedy after tracking, pitch not yet back near fine
    bool last_greedy = true;
  };

  PowerDownRegulator(const ControllerConfig& config, const core::TurbineConfig& turbine,
                     double dt_s);
  void initialise(double generator_speed_rad_s, double pitch_rad, double torque_n_m);
  Outputs step(const Inputs& in);

  // Generator-speed reference of the tracking mode for a demanded power (rated set-point at and
  // above rated power).
  double speed_reference_rad_s(double demanded_power_w) const;
  // P(omega) of the baseline torque law; its inverse is speed_reference_rad_s.
  double law_power_w(double generator_speed_rad_s) const;
  // Tracking-mode torque at a speed for a demanded power.
  double tracking_torque_n_m(double generator_speed_rad_s, double demanded_power_w) const;

  const TorqueLaw& torque_law() const { return torque_law_; }
  const ControllerConfig& config() const { return config_; }
  const State& state() const { return state_; }
  double rated_power_w() const { return rated_power_w_; }
  double generator_efficiency() const { return efficiency_; }
  // w_n the down-regulated pitch gains place (operating_point_pitch_gains.h); NaN without them.
  double placed_pitch_natural_frequency_rad_s() const {
    return tracking_gains_ ? tracking_gains_->placed_natural_frequency_rad_s()
                           : std::numeric_limits<double>::quiet_NaN();
  }

 private:
  ControllerConfig config_;
  double dt_s_;
  double rated_power_w_;
  double efficiency_;
  double gearbox_ratio_;
  double max_torque_n_m_;
  double max_torque_step_n_m_;
  TorqueLaw torque_law_;
  SecondOrderLowPass speed_filter_;
  FirstOrderLowPass reference_filter_;
  GainScheduledPi pitch_pi_;
  std::optional<OperatingPointPitchGains> tracking_gains_;
  std::vector<double> table_speed_rad_s_;  // P(omega) sampled for the inverse
  std::vector<double> table_power_w_;
  State state_;
};

}  // namespace farm::control
