#include "plant/node/closed_loop_trim.h"

#include <limits>

#include "plant/trim/root_solver.h"

namespace farm::sim {

plant::OperatingLaw operating_law(const control::PowerDownRegulator& reg, double p_dem) {
  plant::OperatingLaw op;
  op.fine_pitch_rad = reg.config().pitch.fine_pitch_rad;
  op.torque_n_m = [&reg](double w) { return reg.torque_law().below_rated(w); };
  if (p_dem < reg.rated_power_w()) {
    op.pitch_setpoint_generator_speed_rad_s = reg.speed_reference_rad_s(p_dem);
    op.pitching_torque_n_m = [&reg, p_dem](double w) { return reg.tracking_torque_n_m(w, p_dem); };
  } else {
    op.pitch_setpoint_generator_speed_rad_s = reg.config().pitch.setpoint_generator_speed_rad_s;
    op.pitching_torque_n_m = [&reg](double w) { return reg.torque_law().constant_power(w); };
  }
  return op;
}

plant::OperatingLaw baseline_operating_law(const control::BaselineController& controller) {
  return operating_law(controller.regulator(), std::numeric_limits<double>::infinity());
}

ClosedLoopTrim trim_closed_loop(const plant::TurbineDynamics& turbine,
                                const control::TurbineController& controller, double wind,
                                double p_ref, double f_ref) {
  const auto& reg = controller.regulator();
  ClosedLoopTrim c{plant::trim(turbine, operating_law(reg, p_ref), wind), p_ref, 0.0};
  // The loop holds the estimate F_hat = c F_T on the limit; at a trim v_hat = v, so F_hat = c F_T.
  const double c_cal = controller.thrust_calibration();
  // The loop holds F_hat on its target, (1 - m) F_ref.
  const double f_target = controller.thrust_controller().thrust_target_n(f_ref);
  if (!(c_cal * c.state.outputs.aero.thrust_n > f_target)) return c;
  auto thrust_margin = [&](double p) {
    return f_target -
           c_cal * plant::trim(turbine, operating_law(reg, p), wind).outputs.aero.thrust_n;
  };
  const double p_min = controller.minimum_demanded_power_w();
  const auto bracket = plant::scan_for_descending_root(thrust_margin, p_min, p_ref, 40);
  if (!bracket) return c;  // the limit cannot be met in steady state: start at P_ref
  c.demanded_power_w = plant::refine_root(thrust_margin, *bracket, f_target);
  c.u_w = p_ref - c.demanded_power_w;
  c.state = plant::trim(turbine, operating_law(reg, c.demanded_power_w), wind);
  return c;
}

}  // namespace farm::sim
