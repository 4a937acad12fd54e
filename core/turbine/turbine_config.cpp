#include "core/turbine/turbine_config.h"

#include <cmath>
#include <numbers>

#include "core/config/yaml_reader.h"
#include "core/performance/performance_table.h"

namespace farm::core {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
}

double TowerParameters::stiffness_n_m() const {
  const double w = 2.0 * std::numbers::pi * frequency_hz;
  return modal_mass_kg * w * w;
}

double TowerParameters::damping_n_s_m() const {
  return 2.0 * damping_ratio * modal_mass_kg * 2.0 * std::numbers::pi * frequency_hz;
}

double TurbineConfig::drivetrain_inertia_kg_m2() const {
  const double n = drivetrain.gearbox_ratio;
  return rotor.inertia_kg_m2 + n * n * drivetrain.generator_inertia_kg_m2;
}

double TurbineConfig::rated_rotor_speed_rad_s() const {
  return generator.rated_generator_speed_rad_s / drivetrain.gearbox_ratio;
}

double TurbineConfig::rotor_area_m2() const {
  return std::numbers::pi * rotor.radius_m * rotor.radius_m;
}

TurbineConfig load_turbine_config(const std::filesystem::path& file) {
  YamlMap top(load_yaml_file(file), file);
  TurbineConfig c;
  c.file = file;
  c.name = top.string("name");
  top.string_or("source", "");  // provenance note, free text
  c.air_density_kg_m3 = top.number("air_density_kg_m3", Range::closed(0.5, 1.5));

  const YamlMap rotor = top.map("rotor");
  c.rotor.radius_m = rotor.number("radius_m", Range::positive());
  c.rotor.hub_height_m = rotor.number("hub_height_m", Range::positive());
  c.rotor.inertia_kg_m2 = rotor.number("inertia_kg_m2", Range::positive());
  rotor.finish();
  if (c.rotor.hub_height_m <= c.rotor.radius_m) {
    top.fail("rotor.hub_height_m", "expected a hub height above the rotor radius (" +
                                       std::to_string(c.rotor.radius_m) + " m)");
  }

  const YamlMap dt = top.map("drivetrain");
  c.drivetrain.gearbox_ratio = dt.number("gearbox_ratio", Range::closed(1.0, 1000.0));
  c.drivetrain.generator_inertia_kg_m2 =
      dt.number("generator_inertia_kg_m2", Range::non_negative());
  c.drivetrain.generator_efficiency = dt.number("generator_efficiency", {0.5, 1.0, false, false});
  dt.finish();

  const YamlMap gen = top.map("generator");
  c.generator.rated_power_w = gen.number("rated_power_w", Range::positive());
  c.generator.rated_generator_speed_rad_s =
      gen.number("rated_generator_speed_rad_s", Range::positive());
  c.generator.min_generator_speed_rad_s =
      gen.number("min_generator_speed_rad_s", Range::positive());
  c.generator.max_torque_n_m = gen.number("max_torque_n_m", Range::positive());
  c.generator.max_torque_rate_n_m_s = gen.number("max_torque_rate_n_m_s", Range::positive());
  c.generator.torque_time_constant_s = gen.number("torque_time_constant_s", {0.001, 1.0});
  gen.finish();
  if (c.generator.min_generator_speed_rad_s >= c.generator.rated_generator_speed_rad_s) {
    top.fail("generator.min_generator_speed_rad_s",
             "expected a minimum generator speed below the rated one");
  }
  const double rated_torque = c.generator.rated_power_w / (c.drivetrain.generator_efficiency *
                                                           c.generator.rated_generator_speed_rad_s);
  if (c.generator.max_torque_n_m < rated_torque) {
    top.fail("generator.max_torque_n_m", "expected at least the rated torque P / (eta omega_g) = " +
                                             std::to_string(rated_torque) + " N m");
  }

  const YamlMap pitch = top.map("pitch_actuator");
  c.pitch.min_pitch_rad = pitch.number("min_pitch_deg", Range::closed(-10.0, 30.0)) * kDegToRad;
  c.pitch.max_pitch_rad = pitch.number("max_pitch_deg", Range::closed(0.0, 95.0)) * kDegToRad;
  c.pitch.max_rate_rad_s = pitch.number("max_rate_deg_s", {0.0, 50.0, true, false}) * kDegToRad;
  c.pitch.natural_frequency_rad_s = pitch.number("natural_frequency_rad_s", {0.5, 200.0});
  c.pitch.damping_ratio = pitch.number("damping_ratio", {0.1, 5.0});
  pitch.finish();
  if (c.pitch.max_pitch_rad <= c.pitch.min_pitch_rad) {
    top.fail("pitch_actuator.max_pitch_deg", "expected a maximum pitch above min_pitch_deg");
  }

  const YamlMap tower = top.map("tower");
  c.tower.modal_mass_kg = tower.number("modal_mass_kg", Range::positive());
  c.tower.frequency_hz = tower.number("fore_aft_frequency_hz", {0.01, 10.0});
  c.tower.damping_ratio = tower.number("damping_ratio", {0.0, 1.0});
  tower.finish();

  c.performance_file = top.path("performance_table", "a performance table CSV file");
  top.finish();

  c.performance = std::make_shared<PerformanceSurface>(read_performance_csv(c.performance_file));
  return c;
}

}  // namespace farm::core
