#include "turbine_agent/control/controller_config.h"

#include <cstdio>
#include <numbers>

#include "core/config/yaml_reader.h"
#include "turbine_agent/control/operating_point_pitch_gains.h"
#include "turbine_agent/control/torque_law.h"

namespace farm::control {

using core::Range;
using core::YamlMap;

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;

void require_ascending(const YamlMap& m, const std::string& key, const std::vector<double>& v) {
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (!(v[i] > v[i - 1]))
      m.fail(key + "[" + std::to_string(i) + "]", "expected strictly ascending values");
  }
}
}  // namespace

ControllerConfig load_controller_config(const std::filesystem::path& file,
                                        const core::TurbineConfig& turbine) {
  YamlMap top(core::load_yaml_file(file), file);
  ControllerConfig c;
  c.file = file;
  c.name = top.string("name");
  top.string_or("source", "");

  const YamlMap f = top.map("speed_filter");
  c.speed_filter.corner_frequency_rad_s = f.number("corner_frequency_rad_s", {0.01, 100.0});
  c.speed_filter.damping_ratio = f.number("damping_ratio", {0.0, 5.0});
  f.finish();

  const YamlMap t = top.map("torque");
  c.torque.region2_gain_n_m_s2 = t.number("region2_gain_n_m_s2", Range::positive());
  c.torque.cut_in_generator_speed_rad_s =
      t.number("cut_in_generator_speed_rad_s", Range::non_negative());
  c.torque.region2_generator_speed_rad_s =
      t.number("region2_generator_speed_rad_s", Range::positive());
  c.torque.rated_speed_fraction = t.number_or("rated_speed_fraction", 0.99, {0.9, 1.0});
  c.torque.slip = t.number_or("region25_slip", 0.10, {0.01, 0.5});
  t.finish();
  if (c.torque.region2_generator_speed_rad_s <= c.torque.cut_in_generator_speed_rad_s) {
    top.fail("torque.region2_generator_speed_rad_s",
             "expected a speed above cut_in_generator_speed_rad_s");
  }
  if (c.torque.region2_generator_speed_rad_s >= turbine.generator.rated_generator_speed_rad_s) {
    top.fail("torque.region2_generator_speed_rad_s",
             "expected a speed below the turbine's rated generator speed");
  }

  try {
    make_torque_law(c, turbine);
  } catch (const std::invalid_argument& e) {
    top.fail("torque.region2_gain_n_m_s2", std::string("inconsistent torque law with ") +
                                               turbine.file.string() + ": " + e.what());
  }

  const YamlMap p = top.map("pitch");
  const auto& act = turbine.pitch;
  const double act_min_deg = act.min_pitch_rad / kDegToRad,
               act_max_deg = act.max_pitch_rad / kDegToRad;
  c.pitch.fine_pitch_rad = p.number("fine_pitch_deg", {act_min_deg, act_max_deg}) * kDegToRad;
  c.pitch.switch_pitch_rad = p.number("switch_pitch_deg", {0.0, 10.0}) * kDegToRad;
  c.pitch.max_pitch_rad = p.number("max_pitch_deg", {act_min_deg, act_max_deg}) * kDegToRad;
  c.pitch.max_rate_rad_s = p.number("max_rate_deg_s", {0.0, 50.0, true, false}) * kDegToRad;
  c.pitch.setpoint_generator_speed_rad_s =
      p.number("setpoint_generator_speed_rad_s", Range::positive());
  const YamlMap gs = p.map("gain_schedule");
  c.pitch.schedule_pitch_rad = gs.numbers("pitch_rad", {-0.2, 1.6});
  c.pitch.kp_s = gs.numbers("kp_s");
  c.pitch.ki = gs.numbers("ki");
  gs.finish();
  p.finish();
  require_ascending(gs, "pitch_rad", c.pitch.schedule_pitch_rad);
  if (c.pitch.kp_s.size() != c.pitch.schedule_pitch_rad.size()) {
    gs.fail("kp_s", "expected as many values as pitch_rad (" +
                        std::to_string(c.pitch.schedule_pitch_rad.size()) + ")");
  }
  if (c.pitch.ki.size() != c.pitch.schedule_pitch_rad.size()) {
    gs.fail("ki", "expected as many values as pitch_rad (" +
                      std::to_string(c.pitch.schedule_pitch_rad.size()) + ")");
  }
  if (c.pitch.max_pitch_rad <= c.pitch.fine_pitch_rad) {
    top.fail("pitch.max_pitch_deg", "expected a maximum pitch above fine_pitch_deg");
  }
  if (c.pitch.max_rate_rad_s > act.max_rate_rad_s * (1 + 1e-9)) {
    top.fail("pitch.max_rate_deg_s",
             "expected at most the actuator's max_rate_deg_s in " + turbine.file.string());
  }
  const YamlMap dr = top.map("down_regulator");
  c.down_regulator.speed_reference_corner_frequency_rad_s =
      dr.number("speed_reference_corner_frequency_rad_s", {0.001, 100.0});
  if (dr.has("pitch_gains")) {
    const YamlMap pg = dr.map("pitch_gains");
    c.down_regulator.operating_point_gains = true;
    c.down_regulator.pitch_damping_ratio = pg.number("damping_ratio", {0.05, 5.0});
    c.down_regulator.pitch_natural_frequency_rad_s =
        pg.number("natural_frequency_rad_s", {0.01, 10.0});
    c.down_regulator.max_gain_factor = pg.number_or("max_gain_factor", 1.0, {0.1, 100.0});
    c.down_regulator.pitch_min_phase_margin_deg =
        pg.number_or("min_phase_margin_deg", 30.0, {0.0, 89.0});
    // The most any frequency keeps: the placed loop's margin as w_n -> 0, where the lags vanish
    // (evaluated at 1 % of w_n, where the placement gives up).
    OperatingPointPitchGains::Parameters lag;
    lag.speed_filter_corner_rad_s = c.speed_filter.corner_frequency_rad_s;
    lag.speed_filter_damping_ratio = c.speed_filter.damping_ratio;
    lag.actuator_natural_frequency_rad_s = turbine.pitch.natural_frequency_rad_s;
    lag.actuator_damping_ratio = turbine.pitch.damping_ratio;
    const double most = OperatingPointPitchGains::placed_phase_margin_deg(
        lag, c.down_regulator.pitch_damping_ratio,
        0.01 * c.down_regulator.pitch_natural_frequency_rad_s);
    if (c.down_regulator.pitch_min_phase_margin_deg >= most - 0.1) {
      char what[160];
      std::snprintf(what, sizeof what,
                    "expected a phase margin below %.1f deg, the most the placed speed loop keeps "
                    "with damping_ratio %.2f",
                    most - 0.1, c.down_regulator.pitch_damping_ratio);
      pg.fail("min_phase_margin_deg", what);
    }
    pg.finish();
  }
  dr.finish();

  const YamlMap we = top.map("wind_speed_estimator");
  c.wind_estimator.gamma_m_rad = we.number("gamma_m_rad", Range::non_negative());
  c.wind_estimator.beta_m_rad_s = we.number("beta_m_rad_s", Range::positive());
  we.finish();

  const YamlMap th = top.map("thrust_control");
  c.thrust.calibration = th.number_or("calibration", 1.0, {0.5, 1.5});
  c.thrust.model = th.choice("model", {"identified", "paper"});
  auto read_model = [&](const std::string& key) {
    const YamlMap m = th.map(key);
    FirstOrderModel g;
    g.a_n_per_w_s = m.number("a_n_per_w_s", Range::positive());
    g.b_per_s = m.number("b_per_s", Range::positive());
    m.finish();
    return g;
  };
  c.thrust.identified = read_model("identified");
  c.thrust.paper = read_model("paper");
  c.thrust.damping_ratio = th.number("damping_ratio", {0.0, 5.0, true, false});
  c.thrust.min_demanded_power_w = th.number_or("min_demanded_power_w", 0.0, Range::non_negative());
  c.thrust.thrust_margin = th.number_or("thrust_margin", 0.0, {0.0, 0.5, false, true});
  c.thrust.feedforward = th.boolean_or("feedforward", true);
  c.thrust.feedforward_corner_frequency_rad_s =
      th.number_or("feedforward_corner_frequency_rad_s",
                   c.down_regulator.speed_reference_corner_frequency_rad_s, {0.0, 100.0});
  if (th.has("schedule")) {
    const YamlMap sc = th.map("schedule");
    c.thrust.schedule_wind_m_s = sc.numbers("wind_m_s", {0.0, 50.0});
    c.thrust.schedule_kp_w_per_n = sc.numbers("kp_w_per_n", Range::non_negative());
    c.thrust.schedule_ki_w_per_n_s = sc.numbers("ki_w_per_n_s", Range::positive());
    require_ascending(sc, "wind_m_s", c.thrust.schedule_wind_m_s);
    const std::size_t n = c.thrust.schedule_wind_m_s.size();
    if (c.thrust.schedule_kp_w_per_n.size() != n) {
      sc.fail("kp_w_per_n", "expected as many values as wind_m_s (" + std::to_string(n) + ")");
    }
    if (c.thrust.schedule_ki_w_per_n_s.size() != n) {
      sc.fail("ki_w_per_n_s", "expected as many values as wind_m_s (" + std::to_string(n) + ")");
    }
    sc.finish();
  }
  th.finish();
  if (c.thrust.min_demanded_power_w >= turbine.generator.rated_power_w) {
    top.fail("thrust_control.min_demanded_power_w",
             "expected a power below the turbine's rated power");
  }
  top.finish();
  return c;
}

TorqueLaw make_torque_law(const ControllerConfig& c, const core::TurbineConfig& t) {
  TorqueLaw::Parameters p;
  p.region2_gain_n_m_s2 = c.torque.region2_gain_n_m_s2;
  p.cut_in_generator_speed_rad_s = c.torque.cut_in_generator_speed_rad_s;
  p.region2_generator_speed_rad_s = c.torque.region2_generator_speed_rad_s;
  p.rated_generator_speed_rad_s = t.generator.rated_generator_speed_rad_s;
  p.rated_speed_fraction = c.torque.rated_speed_fraction;
  p.slip = c.torque.slip;
  p.rated_power_w = t.generator.rated_power_w;
  p.generator_efficiency = t.drivetrain.generator_efficiency;
  p.max_torque_n_m = t.generator.max_torque_n_m;
  return TorqueLaw(p);
}

}  // namespace farm::control
