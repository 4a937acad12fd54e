#include "recorder/results/turbine_channels.h"

#include <numbers>

namespace farm::sim {

namespace {
constexpr double kRadSToRpm = 30.0 / std::numbers::pi;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
}  // namespace

std::vector<std::string> turbine_channel_names(bool with_limit) {
  std::vector<std::string> c = {"Time_s",       "Wind_m_s",      "WindEst_m_s",  "RotSpeed_rpm",
                                "GenSpeed_rpm", "GenPwr_kW",     "PwrRef_kW",    "PwrDem_kW",
                                "PwrAvail_kW",  "u_kW",          "RotThrust_kN", "ThrustEst_kN",
                                "BldPitch_deg", "BldPitchC_deg", "GenTq_kNm",    "GenTqC_kNm",
                                "RotTorq_kNm",  "TwrBsMyt_kNm",  "TTDspFA_m",    "TTVelFA_m_s",
                                "RtTSR",        "RtAeroCp",      "RtAeroCt",     "Mode",
                                "Greedy",       "Region"};
  if (with_limit) c.push_back("ThrustLim_kN");
  return c;
}

void append_turbine_row(std::vector<double>& row, double t, double wind,
                        const plant::TurbineOutputs& y, double tower_top_velocity_m_s,
                        const control::TurbineControllerOutputs& u, bool with_limit) {
  row.insert(row.end(), {t,
                         wind,
                         u.wind_estimate_m_s,
                         y.rotor_speed_rad_s * kRadSToRpm,
                         y.generator_speed_rad_s * kRadSToRpm,
                         y.electrical_power_w * 1e-3,
                         u.power_reference_w * 1e-3,
                         u.demanded_power_w * 1e-3,
                         u.available_power_w * 1e-3,
                         u.u_w * 1e-3,
                         y.aero.thrust_n * 1e-3,
                         u.thrust_estimate_n * 1e-3,
                         y.pitch_rad * kRadToDeg,
                         u.pitch_command_rad * kRadToDeg,
                         y.generator_torque_n_m * 1e-3,
                         u.torque_command_n_m * 1e-3,
                         y.aero.aero_torque_n_m * 1e-3,
                         y.tower_base_moment_n_m * 1e-3,
                         y.tower_top_displacement_m,
                         tower_top_velocity_m_s,
                         y.aero.tip_speed_ratio,
                         y.aero.cp,
                         y.aero.ct,
                         static_cast<double>(u.mode),
                         u.greedy ? 1.0 : 0.0,
                         u.region});
  if (with_limit) row.push_back(u.thrust_limit_n * 1e-3);
}

control::TurbineMeasurement measurement_of(const plant::TurbineOutputs& y) {
  return {y.rotor_speed_rad_s, y.generator_speed_rad_s, y.generator_torque_n_m, y.pitch_rad,
          y.electrical_power_w};
}

}  // namespace farm::sim
