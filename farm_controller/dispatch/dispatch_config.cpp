#include "farm_controller/dispatch/dispatch_config.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <utility>

#include "core/config/input_file.h"
#include "core/signals/signal.h"

namespace farm::farmctl {

namespace {

const std::vector<std::string> kDemandTypes = {
    "constant", "steps", "ramps", "csv", "agc", "available", "fraction_of_available"};

std::string num(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

std::string join_ids(const std::vector<int>& ids) {
  std::string s;
  for (std::size_t i = 0; i < ids.size(); ++i) s += (i ? ", " : "") + std::to_string(ids[i]);
  return s;
}

void require_non_negative(const core::YamlMap& m, const std::string& key, double v) {
  if (v < 0) m.fail(key, "a farm demand must be >= 0 W, got " + num(v));
}

// A demand given as a core signal must be >= 0 W everywhere. Every signal kind interpolates
// linearly or holds between its knots, so checking the knots (and CSV rows) is enough.
// `parse_signal` has already validated the structure; this reads the same keys again.
void check_signal_non_negative(const core::YamlMap& block, const std::string& key) {
  const YAML::Node node = block.node(key);
  if (node.IsScalar()) {
    require_non_negative(block, key, node.as<double>());
    return;
  }
  const core::YamlMap m = block.map(key);
  const std::string type = m.string("type");
  if (type == "constant") {
    require_non_negative(m, "value", m.number("value"));
  } else if (type == "steps" || type == "ramps") {
    if (type == "steps") require_non_negative(m, "initial", m.number("initial"));
    const std::vector<double> values = m.numbers("values");
    for (std::size_t i = 0; i < values.size(); ++i) {
      require_non_negative(m, "values[" + std::to_string(i) + "]", values[i]);
    }
  } else if (type == "csv") {
    const auto file = m.path("file", "a CSV file of the farm demand");
    const double scale = m.number_or("scale", 1.0);
    const double offset = m.number_or("offset", 0.0);
    const core::CsvSeries s =
        core::read_csv_series(file, m.string_or("time_column", "time_s"), m.string("column"));
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      const double v = offset + scale * s.values[i];
      if (v < 0) {
        m.fail("file", "a farm demand must be >= 0 W, but '" + file.string() + "' gives " + num(v) +
                           " W at t = " + num(s.times_s[i]) + " s");
      }
    }
  } else if (type == "agc") {
    const double base = m.number("base");
    const double amplitude = m.number("amplitude");
    const auto file = m.has("file") ? m.path("file", "a CSV file of the farm demand")
                                    : core::default_agc_signal_path();
    const core::CsvSeries s = core::read_csv_series(file, "time_s", "r");
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      const double v = base + amplitude * s.values[i];
      if (v < 0) {
        m.fail("base", "a farm demand must be >= 0 W, but base + amplitude r(t) = " + num(v) +
                           " W at t = " + num(s.times_s[i]) + " s of '" + file.string() + "'");
      }
    }
  }
}

core::SignalPtr default_regulation(const core::YamlMap& m) {
  const auto file = core::default_agc_signal_path();
  if (file.empty() || !core::is_existing_file(file)) {
    m.fail("regulation",
           "missing, and the default AGC test signal is not available here; give `regulation:` "
           "(a signal of r(t), e.g. {type: csv, file: my_agc.csv, column: r})");
  }
  core::CsvSeries s = core::read_csv_series(file, "time_s", "r");
  return core::make_time_series(std::move(s.times_s), std::move(s.values),
                                core::Interpolation::kLinear);
}

void parse_demand(const core::YamlMap& block, DispatchConfig& c) {
  const YAML::Node node = block.node("demand");
  std::string type = "constant";
  if (node.IsMap()) {
    const core::YamlMap m = block.map("demand");
    type = m.choice("type", kDemandTypes);  // names all our forms in its error
  } else if (!node.IsScalar()) {
    block.fail("demand", "expected a number (W) or a mapping with `type:` one of {" +
                             join(kDemandTypes) + "}");
  }
  c.demand_type = type;
  if (type == "available") {
    const core::YamlMap m = block.map("demand");
    m.string("type");
    m.finish();
    c.demand.kind = FarmDemand::Kind::kAvailable;
  } else if (type == "fraction_of_available") {
    const core::YamlMap m = block.map("demand");
    m.string("type");
    c.demand.kind = FarmDemand::Kind::kFractionOfAvailable;
    c.demand.base_fraction = m.number("base_fraction", core::Range::non_negative());
    c.demand.amplitude_fraction = m.number("amplitude_fraction", core::Range::non_negative());
    if (c.demand.amplitude_fraction > c.demand.base_fraction) {
      m.fail("amplitude_fraction", "expected <= base_fraction (" + num(c.demand.base_fraction) +
                                       ") so that the demand stays >= 0 W for |r| <= 1, got " +
                                       num(c.demand.amplitude_fraction));
    }
    c.demand.regulation =
        m.has("regulation") ? core::parse_signal(m, "regulation") : default_regulation(m);
    m.finish();
  } else {
    c.demand.kind = FarmDemand::Kind::kSignal;
    c.demand.signal = core::parse_signal(block, "demand");
    check_signal_non_negative(block, "demand");
  }
}

void parse_options(const core::YamlMap& block, DispatchConfig& c) {
  DispatchOptions& o = c.dispatch;
  o.stale_after_steps = 3L * c.period_steps;
  const auto d = block.optional_map("dispatch");
  if (!d) return;
  o.split = d->choice_or("split", {"proportional", "equal"}, "proportional") == "equal"
                ? Split::kEqual
                : Split::kProportional;
  o.redistribution = d->boolean_or("redistribution", o.redistribution);
  o.integral_time_s = d->number_or("integral_time_s", o.integral_time_s, core::Range::positive());
  o.response_time_constant_s = d->number_or("response_time_constant_s", o.response_time_constant_s,
                                            core::Range::non_negative());
  o.transfer_time_constant_s = d->number_or("transfer_time_constant_s", o.transfer_time_constant_s,
                                            core::Range::non_negative());
  o.stale_after_steps =
      d->integer_or("stale_after_steps", static_cast<int>(o.stale_after_steps), 0);
  o.saturation_tolerance_fraction =
      d->number_or("saturation_tolerance_fraction", o.saturation_tolerance_fraction,
                   core::Range{0.0, 1.0, false, true});
  o.saturation_tolerance_w =
      d->number_or("saturation_tolerance_w", o.saturation_tolerance_w, core::Range::non_negative());
  o.limited_turbines_take_over =
      d->boolean_or("limited_turbines_take_over", o.limited_turbines_take_over);
  o.hold_at_limit = d->boolean_or("hold_at_limit", o.hold_at_limit);
  d->finish();
}

double parse_thrust_limit(const core::YamlMap& st) {
  if (!st.has("thrust_limit_n")) return kNoThrustLimit;
  const YAML::Node n = st.node("thrust_limit_n");
  if (n.IsNull() || (n.IsScalar() && n.Scalar() == "none")) return kNoThrustLimit;
  return st.number("thrust_limit_n", core::Range::positive());
}

void parse_health(const core::YamlMap& block, DispatchConfig& c) {
  c.health.turbines.assign(c.turbine_ids.size(), {});
  if (!block.has("health")) return;
  std::vector<std::string> seen(c.turbine_ids.size());
  const std::vector<core::YamlMap> entries = block.list_of_maps("health");
  for (std::size_t e = 0; e < entries.size(); ++e) {
    const core::YamlMap& h = entries[e];
    const int id = h.integer("turbine");
    const auto it = std::find(c.turbine_ids.begin(), c.turbine_ids.end(), id);
    if (it == c.turbine_ids.end()) {
      h.fail("turbine", "unknown turbine " + std::to_string(id) + "; the farm has turbines {" +
                            join_ids(c.turbine_ids) + "}");
    }
    const auto index = static_cast<std::size_t>(it - c.turbine_ids.begin());
    if (!seen[index].empty()) {
      h.fail("turbine", "turbine " + std::to_string(id) + " already has a health entry (" +
                            seen[index] + "); list all its states under one entry");
    }
    seen[index] = h.key_path("turbine");
    std::vector<HealthState>& out = c.health.turbines[index];
    for (const core::YamlMap& st : h.list_of_maps("states")) {
      HealthState s;
      s.from_s = st.number("from_s", core::Range::non_negative());
      s.until_s = st.has("until_s") ? st.number("until_s", core::Range::non_negative())
                                    : std::numeric_limits<double>::infinity();
      if (!(s.until_s > s.from_s)) {
        st.fail("until_s",
                "expected a time after from_s (" + num(s.from_s) + " s), got " + num(s.until_s));
      }
      s.thrust_limit_n = parse_thrust_limit(st);
      s.label = st.string_or("label", "");
      if (!out.empty()) {
        const HealthState& prev = out.back();
        if (!(s.from_s > prev.from_s)) {
          st.fail("from_s", "overlaps the previous state, which starts at " + num(prev.from_s) +
                                " s: states must be in time order and not overlap");
        }
        if (std::isfinite(prev.until_s) && s.from_s < prev.until_s) {
          st.fail("from_s",
                  "overlaps the previous state, which lasts until " + num(prev.until_s) + " s");
        }
      }
      st.finish();
      out.push_back(std::move(s));
    }
    h.finish();
  }
}

}  // namespace

DispatchConfig parse_dispatch_config(const core::YamlMap& block,
                                     const std::vector<int>& turbine_ids) {
  DispatchConfig c;
  c.file = block.file();
  c.turbine_ids = turbine_ids;
  c.period_steps = block.integer_or("period_steps", 1, 1);
  parse_demand(block, c);
  parse_options(block, c);
  parse_health(block, c);
  block.finish();
  return c;
}

DispatchConfig load_dispatch_config(const std::filesystem::path& file,
                                    const std::vector<int>& turbine_ids) {
  const core::YamlMap top(core::load_yaml_file(file), file);
  return parse_dispatch_config(top.map("farm_controller"), turbine_ids);
}

PowerDispatcher::Parameters make_dispatcher_parameters(const DispatchOptions& o,
                                                       std::vector<double> rated_power_w) {
  PowerDispatcher::Parameters p;
  p.rated_power_w = std::move(rated_power_w);
  p.split = o.split;
  p.redistribution = o.redistribution;
  p.integral_time_s = o.integral_time_s;
  p.response_time_constant_s = o.response_time_constant_s;
  p.transfer_time_constant_s = o.transfer_time_constant_s;
  p.stale_after_steps = o.stale_after_steps;
  p.saturation_tolerance_fraction = o.saturation_tolerance_fraction;
  p.saturation_tolerance_w = o.saturation_tolerance_w;
  p.limited_turbines_take_over = o.limited_turbines_take_over;
  p.hold_at_limit = o.hold_at_limit;
  p.lost_power_fraction = o.lost_power_fraction;
  return p;
}

}  // namespace farm::farmctl
