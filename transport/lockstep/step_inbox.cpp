#include "transport/lockstep/step_inbox.h"

#include <cmath>

namespace farm::transport::lockstep {

void RejectionCounts::count(Rejection r) {
  switch (r) {
    case Rejection::kNonFinite:
      ++non_finite;
      break;
    case Rejection::kOutOfRange:
      ++out_of_range;
      break;
    case Rejection::kUnknownTurbine:
      ++unknown_turbine;
      break;
    case Rejection::kPastStep:
      ++past_step;
      break;
    case Rejection::kDuplicate:
      ++duplicate;
      break;
    case Rejection::kForeignWriter:
      ++foreign_writer;
      break;
  }
}

void RejectionCounts::add_to(ParticipantReport& r) const {
  r.rejected_non_finite += non_finite;
  r.rejected_out_of_range += out_of_range;
  r.rejected_unknown_turbine += unknown_turbine;
  r.rejected_past_step += past_step;
  r.rejected_duplicate += duplicate;
  r.rejected_foreign_writer += foreign_writer;
}

namespace {
using Result = std::optional<std::pair<Rejection, std::string>>;
Result finite(double v, const char* field) {
  if (std::isfinite(v)) return std::nullopt;
  return std::pair{Rejection::kNonFinite, std::string(field) + " is " + std::to_string(v)};
}
}  // namespace

Result check_command(const TurbineCommand& c) {
  if (auto r = finite(c.pitch_command_rad, "pitch_command_rad")) return r;
  return finite(c.torque_command_n_m, "torque_command_n_m");
}

Result check_reference(const FarmReference& r) {
  if (auto bad = finite(r.power_reference_w, "power_reference_w")) return bad;
  if (r.power_reference_w < 0)
    return std::pair{Rejection::kOutOfRange,
                     "power_reference_w " + std::to_string(r.power_reference_w) + " < 0"};
  if (std::isnan(r.thrust_limit_n) || r.thrust_limit_n == -INFINITY)
    return std::pair{Rejection::kNonFinite,
                     "thrust_limit_n is " + std::to_string(r.thrust_limit_n)};
  if (r.thrust_limit_n <= 0)
    return std::pair{Rejection::kOutOfRange,
                     "thrust_limit_n " + std::to_string(r.thrust_limit_n) + " <= 0"};
  if (r.hold_steps < 1) return std::pair{Rejection::kOutOfRange, "hold_steps 0 < 1"};
  return std::nullopt;
}

Result check_measurement(const TurbineMeasurement& m) {
  for (double v : {m.rotor_speed_rad_s, m.generator_speed_rad_s, m.generator_torque_n_m,
                   m.pitch_rad, m.electrical_power_w})
    if (auto r = finite(v, "a measurement")) return r;
  return std::nullopt;
}

Result check_status(const TurbineStatus& s) {
  for (double v : {s.power_reference_w, s.demanded_power_w, s.u_w, s.power_w, s.thrust_estimate_n,
                   s.wind_estimate_m_s, s.available_power_w, s.region})
    if (auto r = finite(v, "a status value")) return r;
  if (std::isnan(s.thrust_limit_n))
    return std::pair{Rejection::kNonFinite, std::string("thrust_limit_n is nan")};
  return std::nullopt;
}

}  // namespace farm::transport::lockstep
