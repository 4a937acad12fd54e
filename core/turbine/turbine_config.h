#pragma once
// TurbineConfig: one turbine type, read from YAML (configs/turbines/NAME.yaml).
//
// Everything is SI inside: speeds in rad/s, torques in N m, angles in rad, power in W.
// The YAML keys carry their units in their names (`rated_generator_speed_rad_s`); pitch limits
// are given in degrees in the file (`min_pitch_deg`) because that is how people read them, and
// converted here. Unknown keys, missing keys and out-of-range values are ConfigErrors naming the
// file and the key path.
#include <filesystem>
#include <memory>
#include <string>

#include "core/performance/performance_surface.h"

namespace farm::core {

struct RotorParameters {
  double radius_m = 0;
  double hub_height_m = 0;
  double inertia_kg_m2 = 0;  // rotor (blades + hub) about the shaft
};

struct DrivetrainParameters {
  double gearbox_ratio = 1;            // N: generator speed / rotor speed
  double generator_inertia_kg_m2 = 0;  // on the high-speed shaft
  double generator_efficiency = 1;     // eta: P_el = eta * tau_g * omega_g
};

struct GeneratorParameters {
  double rated_power_w = 0;                // electrical
  double rated_generator_speed_rad_s = 0;  // HSS
  double min_generator_speed_rad_s = 0;    // HSS, lower end of variable-speed operation
  double max_torque_n_m = 0;               // HSS
  double max_torque_rate_n_m_s = 0;
  double torque_time_constant_s = 0;  // first-order lag of the converter
};

struct PitchActuatorParameters {
  double min_pitch_rad = 0;
  double max_pitch_rad = 0;
  double max_rate_rad_s = 0;
  double natural_frequency_rad_s = 0;  // second-order actuator
  double damping_ratio = 0;
};

// First fore-aft tower mode as a single-degree-of-freedom oscillator at hub height.
struct TowerParameters {
  double modal_mass_kg = 0;
  double frequency_hz = 0;
  double damping_ratio = 0;  // fraction of critical (structural only; aerodynamic damping
                             // comes from the relative wind in the plant)
  double stiffness_n_m() const;
  double damping_n_s_m() const;
};

struct TurbineConfig {
  std::string name;
  std::filesystem::path file;  // where it was read from
  double air_density_kg_m3 = 1.225;
  RotorParameters rotor;
  DrivetrainParameters drivetrain;
  GeneratorParameters generator;
  PitchActuatorParameters pitch;
  TowerParameters tower;
  std::filesystem::path performance_file;
  std::shared_ptr<const PerformanceSurface> performance;

  // J = J_rotor + N^2 J_gen: drivetrain inertia on the low-speed shaft.
  double drivetrain_inertia_kg_m2() const;
  double rated_rotor_speed_rad_s() const;
  double rotor_area_m2() const;
};

TurbineConfig load_turbine_config(const std::filesystem::path& file);

}  // namespace farm::core
