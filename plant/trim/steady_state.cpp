#include "plant/trim/steady_state.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "plant/trim/root_solver.h"

namespace farm::plant {

namespace {
constexpr int kScanPoints = 400;

SteadyState make_state(const TurbineDynamics& t, double omega_r, double pitch, double torque,
                       double wind, bool pitching) {
  using S = TurbineState;
  SteadyState s;
  s.pitching = pitching;
  s.x[S::kRotorSpeed] = omega_r;
  s.x[S::kPitch] = pitch;
  s.x[S::kGenTorque] = torque;
  // Static tower deflection: thrust at v_rel = v (the tower is at rest).
  const AeroLoads a = t.aero(omega_r, pitch, wind);
  s.x[S::kTowerTopDisp] = a.thrust_n / t.config().tower.stiffness_n_m();
  s.inputs = {wind, pitch, torque};
  s.outputs = t.outputs(s.x.data(), s.inputs);
  return s;
}
}  // namespace

SteadyState trim(const TurbineDynamics& turbine, const OperatingLaw& law, double wind_m_s) {
  const auto& c = turbine.config();
  const double n = c.drivetrain.gearbox_ratio;
  const double torque_scale =
      c.generator.rated_power_w / c.generator.rated_generator_speed_rad_s * n;

  // Speed balance at fine pitch.
  auto speed_residual = [&](double omega_r) {
    return turbine.aero(omega_r, law.fine_pitch_rad, wind_m_s).aero_torque_n_m -
           n * law.torque_n_m(n * omega_r);
  };
  const double omega_set_r = law.pitch_setpoint_generator_speed_rad_s / n;
  const double omega_max = 1.5 * std::max(omega_set_r, c.rated_rotor_speed_rad_s());
  const auto speed_bracket =
      scan_for_descending_root(speed_residual, 0.02 * omega_max, omega_max, kScanPoints);
  if (speed_bracket) {
    const double omega_r = refine_root(speed_residual, *speed_bracket, torque_scale);
    if (omega_r <= omega_set_r) {
      return make_state(turbine, omega_r, law.fine_pitch_rad, law.torque_n_m(n * omega_r), wind_m_s,
                        false);
    }
  }

  // Pitch loop active: speed held at its set-point, pitch sheds the excess.
  const double torque = law.pitching_torque_n_m(law.pitch_setpoint_generator_speed_rad_s);
  auto pitch_residual = [&](double pitch) {
    return turbine.aero(omega_set_r, pitch, wind_m_s).aero_torque_n_m - n * torque;
  };
  const double pitch_hi = std::min(c.pitch.max_pitch_rad, c.performance->pitch_max_rad());
  const auto pitch_bracket =
      scan_for_descending_root(pitch_residual, law.fine_pitch_rad, pitch_hi, kScanPoints);
  if (!pitch_bracket) {
    throw NoOperatingPoint("trim: no steady operating point of " + c.name + " at " +
                           std::to_string(wind_m_s) +
                           " m/s (below cut-in, or more power than the pitch range can shed)");
  }
  const double pitch = refine_root(pitch_residual, *pitch_bracket, torque_scale);
  return make_state(turbine, omega_set_r, pitch, torque, wind_m_s, true);
}

}  // namespace farm::plant
