#include "scenario/farm_scenario.h"

#include "scenario/controller_model.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "core/config/yaml_reader.h"
#include "scenario/run_header.h"

namespace farm::sim {

bool is_farm_scenario(const std::filesystem::path& file) {
  return static_cast<bool>(core::load_yaml_file(file)["farm"]);
}

namespace {
TurbineReferenceSignals parse_references(const core::YamlMap& m, TurbineReferenceSignals r) {
  if (m.has("power_w")) r.power_w = core::parse_signal(m, "power_w");
  if (m.has("thrust_limit_n")) r.thrust_limit_n = core::parse_signal(m, "thrust_limit_n");
  r.thrust_limit_from_s =
      m.number_or("thrust_limit_from_s", r.thrust_limit_from_s, core::Range::non_negative());
  return r;
}
}  // namespace

FarmScenario load_farm_scenario(const std::filesystem::path& file) {
  core::YamlMap top(core::load_yaml_file(file), file);
  FarmScenario s;
  s.file = file;
  apply_run_header(read_run_header(top, file), s);
  s.farm = core::load_farm_config(top.path("farm", "a farm file"));

  // Controllers: one file for all, or one per turbine type.
  const std::size_t n = s.farm.turbines.size();
  if (top.has("controller") == top.has("controllers")) {
    top.fail("controller",
             "expected exactly one of `controller` (all turbines) or `controllers` "
             "(per turbine type)");
  }
  std::map<std::string, std::filesystem::path> by_type;
  std::optional<core::YamlMap> per_type;
  if (top.has("controllers")) per_type = top.map("controllers");
  ControllerModel model;
  if (const auto block = top.optional_map("controller_model")) {
    model = read_controller_model(*block, true);
    for (const int id : model.turbine_ids) {
      const bool known = std::any_of(s.farm.turbines.begin(), s.farm.turbines.end(),
                                     [id](const auto& t) { return t.id == id; });
      if (!known)
        block->fail("turbines", "expected ids of the farm's turbines, got " + std::to_string(id));
    }
  }
  for (const auto& t : s.farm.turbines) {
    if (!t.type->dynamics) {
      top.fail("farm", "turbine " + std::to_string(t.id) + " has type '" + t.type->name +
                           "' with no dynamic model (a FLORIS power/thrust table only): give our "
                           "turbine YAML for it to run in time (farmsim steady takes it as is)");
    }
    std::filesystem::path controller_file;
    if (per_type) {
      if (!per_type->has(t.type->name)) {
        per_type->fail(t.type->name, "missing controller for turbine type '" + t.type->name + "'");
      }
      controller_file = per_type->path(t.type->name, "a controller file");
    } else {
      controller_file = top.path("controller", "a controller file");
    }
    const bool mismatched = model.applies_to(t.id);
    s.controller_turbines.push_back(mismatched ? model.controller_turbine(*t.type->dynamics)
                                               : *t.type->dynamics);
    s.controllers.push_back(
        control::load_controller_config(controller_file, s.controller_turbines.back()));
    if (mismatched) s.controllers.back().thrust.calibration *= model.thrust_bias;
  }
  if (per_type) per_type->finish();

  if (const auto wd = top.optional_map("wake_dynamics")) {
    s.wake_dynamics.wake_step_s = wd->number_or("wake_step_s", 1.0, {0.01, 60.0});
    s.wake_dynamics.ct_filter_time_constant_s =
        wd->number_or("ct_filter_time_constant_s", 5.0, {0.01, 600.0});
    s.wake_dynamics.advection_factor = wd->number_or("advection_factor", 1.0, {0.3, 1.5});
    wd->finish();
  }
  const double every = s.wake_dynamics.wake_step_s / s.control_step_s;
  s.wake_every = static_cast<int>(std::lround(every));
  if (s.wake_every < 1 || std::abs(every - s.wake_every) > 1e-9 * every) {
    top.fail("wake_dynamics.wake_step_s", "expected a whole number of control steps");
  }

  s.wind_speed_m_s = core::make_constant(s.farm.ambient.wind_speed_m_s);
  s.wind_direction_deg = core::make_constant(s.farm.ambient.direction_deg);
  s.turbulence_intensity = s.farm.ambient.turbulence_intensity;
  if (const auto w = top.optional_map("wind")) {
    if (w->has("speed_m_s")) {
      const YAML::Node node = w->node("speed_m_s");
      if (node.IsMap() && node["type"] && node["type"].Scalar() == "turbulent") {
        const core::YamlMap tm = w->map("speed_m_s");
        tm.string("type");
        s.turbulent = true;
        s.turbulence_intensity =
            tm.number_or("turbulence_intensity", s.turbulence_intensity, {0.0, 0.5});
        s.turbulence_length_scale_m =
            tm.number_or("length_scale_m", s.turbulence_length_scale_m, core::Range::positive());
        s.wind_speed_m_s = core::make_constant(
            tm.number_or("mean_m_s", s.farm.ambient.wind_speed_m_s, {3.0, 30.0}));
        tm.finish();
      } else {
        s.wind_speed_m_s = core::parse_signal(*w, "speed_m_s");
      }
    }
    if (w->has("direction_deg")) s.wind_direction_deg = core::parse_signal(*w, "direction_deg");
    w->finish();
  }

  for (long k = 0; k <= s.steps; k += s.wake_every) {
    const double t = static_cast<double>(k) * s.control_step_s;
    const double v = s.wind_speed_m_s->at(t);
    if (!(v >= 1.0 && v <= 50.0)) {
      top.fail("wind.speed_m_s", "expected a wind speed in [1, 50] m/s at every time, got " +
                                     std::to_string(v) + " at t = " + std::to_string(t) + " s");
    }
  }

  TurbineReferenceSignals defaults;
  s.references.assign(n, defaults);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& dyn = *s.farm.turbines[i].type->dynamics;
    s.references[i].power_w = core::make_constant(dyn.generator.rated_power_w);
  }
  if (const auto refs = top.optional_map("references")) {
    if (const auto d = refs->optional_map("default")) {
      for (std::size_t i = 0; i < n; ++i) s.references[i] = parse_references(*d, s.references[i]);
      d->finish();
    }
    if (refs->has("turbines")) {
      std::vector<bool> seen(n, false);
      for (const auto& m : refs->list_of_maps("turbines")) {
        const int id = m.integer("id", 1, static_cast<int>(n));
        if (seen[id - 1])
          m.fail("id", "a turbine listed once, got turbine " + std::to_string(id) +
                           " a second time (which entry should win?)");
        seen[id - 1] = true;
        s.references[id - 1] = parse_references(m, s.references[id - 1]);
        m.finish();
      }
    }
    refs->finish();
  }
  if (top.has("farm_controller")) {
    if (top.has("references")) {
      top.fail("references",
               "expected either `references` or `farm_controller`, not both: the "
               "farm controller sets every turbine's references");
    }
    std::vector<int> ids;
    for (const auto& t : s.farm.turbines) ids.push_back(t.id);
    s.farm_controller = farmctl::parse_dispatch_config(top.map("farm_controller"), ids);
  }
  if (const auto rt = top.optional_map("real_time")) {
    auto& r = s.real_time;
    r.agent_hold_time_s = rt->number_or("agent_hold_time_s", r.agent_hold_time_s, {0.0, 600.0});
    if (r.agent_hold_time_s < s.control_step_s) {
      top.fail("real_time.agent_hold_time_s",
               "expected at least one control step (" + std::to_string(s.control_step_s) + " s)");
    }
    r.safe_power_fraction = rt->number_or("safe_power_fraction", r.safe_power_fraction, {0.0, 1.0});
    r.start_lead_s = rt->number_or("start_lead_s", r.start_lead_s, {0.1, 600.0});
    r.recorder_grace_s = rt->number_or("recorder_grace_s", r.recorder_grace_s, {0.0, 600.0});
    rt->finish();
  }
  for (auto& r : s.references) {
    r.thrust_limit_from_step =
        std::lround(std::ceil(r.thrust_limit_from_s / s.control_step_s - 1e-9));
  }
  top.finish();
  return s;
}

}  // namespace farm::sim
