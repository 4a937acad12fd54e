#include "plant/node/closed_loop_trim.h"

#include <limits>
#include <stdexcept>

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

namespace {

// The P_dem floor can lie below what the plant can hold in steady state at this wind: in strong
// wind the pitch range (and the performance table's) cannot shed that much power. The search for
// the limited operating point then starts just above the lowest demanded power that has a trim,
// found by bisection on [floor, P_ref] (P_ref has one: the caller trimmed it). At that edge the
// pitch sits on the end of the table, where the solver may not converge: a failed solve counts
// as no trim, and the search starts 1 % of the way from the edge to P_ref.
double lowest_trimmable_power_w(const plant::TurbineDynamics& turbine,
                                const control::PowerDownRegulator& reg, double wind_m_s,
                                double floor_w, double p_ref_w) {
  auto trimmable = [&](double p_w) {
    try {
      plant::trim(turbine, operating_law(reg, p_w), wind_m_s);
      return true;
    } catch (const std::runtime_error&) {  // NoOperatingPoint, or the solver's failure there
      return false;
    }
  };
  if (trimmable(floor_w)) return floor_w;
  double lo_w = floor_w, hi_w = p_ref_w;
  // 30 halvings of a span of at most rated power: well under a watt.
  for (int i = 0; i < 30; ++i) {
    const double mid_w = 0.5 * (lo_w + hi_w);
    (trimmable(mid_w) ? hi_w : lo_w) = mid_w;
  }
  const double start_w = hi_w + 0.01 * (p_ref_w - hi_w);
  return trimmable(start_w) ? start_w : p_ref_w;
}

}  // namespace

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
  const double p_min =
      lowest_trimmable_power_w(turbine, reg, wind, controller.minimum_demanded_power_w(), p_ref);
  const auto bracket = plant::scan_for_descending_root(thrust_margin, p_min, p_ref, 40);
  if (!bracket) return c;  // the limit cannot be met in steady state: start at P_ref
  c.demanded_power_w = plant::refine_root(thrust_margin, *bracket, f_target);
  c.u_w = p_ref - c.demanded_power_w;
  c.state = plant::trim(turbine, operating_law(reg, c.demanded_power_w), wind);
  return c;
}

}  // namespace farm::sim
