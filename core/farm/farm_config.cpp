#include "core/farm/farm_config.h"

// Two input formats end up in one FarmConfig:
//  - the project's farm YAML (`turbines:` list or `grid:` generator, `ambient:`, `wake:`);
//  - a FLORIS v4 input YAML (`farm:`, `flow_field:`, `wake:`, `solver:`), so a layout that was
//    studied in FLORIS runs here unchanged.
// FLORIS files carry many keys for features we do not model. Those that cannot change the
// answer for the one condition we run (yaw is zero here, so deflection is zero; parameter blocks
// of inactive models; logging) are accepted and ignored. Those that would change it are a
// ConfigError naming the key and what we support, never silently dropped.

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include "core/config/input_file.h"
#include "core/config/yaml_reader.h"

namespace farm::core {

namespace {

namespace fs = std::filesystem;

constexpr double kWattsPerKilowatt = 1e3;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Turbine grid resolution: 1 (hub point only) up to a 16 x 16 grid, far finer than FLORIS needs.
constexpr int kMaxRotorPoints = 16;
// Cubature grid: N = 1 to 6 (N^2 points; FLORIS tabulates up to 10, its examples use 2 to 4).
constexpr int kMaxCubaturePoints = 6;
// Guards against a typo generating millions of turbines; far larger than any real farm.
constexpr int kMaxGridRowsOrColumns = 1000;
// Air densities closer than this are the same for the density check below.
constexpr double kAirDensityTolerance = 1e-6;

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string join(const std::vector<std::string>& v, const std::string& sep = ", ") {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

std::string indexed(const std::string& key, std::size_t i) {
  return key + "[" + std::to_string(i) + "]";
}

// A mapping together with its raw node, so keys outside a supported set can be reported with
// the set (YamlMap::finish only knows a key was not read, not what we do support).
struct Block {
  YAML::Node node;
  YamlMap map;
};

Block block(const YamlMap& parent, const std::string& key) {
  YAML::Node n = parent.node(key);
  if (!n.IsMap()) parent.fail(key, "expected a mapping of keys to values");
  return {n, YamlMap(n, parent.file(), parent.key_path(key))};
}

std::optional<Block> optional_block(const YamlMap& parent, const std::string& key) {
  if (!parent.has(key)) return std::nullopt;
  return block(parent, key);
}

// Every key of `b` must be in `supported`; checked before reading so that an unsupported FLORIS
// feature is reported as such rather than as a typo.
void only_supported(const Block& b, const std::vector<std::string>& supported) {
  for (auto it = b.node.begin(); it != b.node.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    if (std::find(supported.begin(), supported.end(), key) == supported.end()) {
      b.map.fail(key, "not supported by farmsim (supported keys here: " + join(supported) + ")");
    }
  }
}

// A `type` value is a path when it looks like one; otherwise a name looked up in a library.
bool looks_like_path(const std::string& s) {
  const fs::path p(s);
  return s.find('/') != std::string::npos || p.extension() == ".yaml" || p.extension() == ".yml";
}

// The one condition of a FLORIS `flow_field` list. Sweeps belong to the command line, where
// each point is its own run with its own results.
double single_condition(const YamlMap& m, const std::string& key, Range range) {
  const std::vector<double> v = m.numbers(key, range, 1);
  if (v.size() != 1) {
    m.fail(key, "expected exactly one value, got " + std::to_string(v.size()) +
                    ": a farm file describes one condition; sweep with `farmsim steady "
                    "--direction/--wind-speed` instead");
  }
  return v.front();
}

double reference_height(const YamlMap& m, const std::string& key, std::optional<double> fallback) {
  const double h = fallback ? m.number_or(key, *fallback) : m.number(key);
  if (h != -1.0 && !(h > 0.0)) m.fail(key, "expected -1 (the hub height) or a height > 0 m");
  return h;
}

// ---------------------------------------------------------------------------------------------
// Turbine types

struct LoadedType {
  std::shared_ptr<const FarmTurbineType> type;
  std::optional<double> table_air_density_kg_m3;  // FLORIS ref_air_density, when given
  std::string table_air_density_where;            // "file: key" of that value, for messages
};

// A FLORIS v4 turbine definition (a turbine YAML, or an inline entry of farm.turbine_type).
LoadedType read_floris_turbine(const YAML::Node& node, const fs::path& file,
                               const std::string& prefix, const fs::path& type_file) {
  const Block t{node, YamlMap(node, file, prefix)};
  // FLORIS v3 files have a Cp table under `power` and `thrust`; reading them as v4 would turn
  // Cp into kilowatts, so they get their own message.
  for (const char* v3 : {"pP", "pT", "ref_density_cp_ct", "ref_tilt_cp_ct"}) {
    if (t.map.has(v3)) {
      t.map.fail(v3,
                 "a FLORIS v3 turbine key: farmsim reads the FLORIS v4 turbine format "
                 "(power_thrust_table with power in kW, thrust_coefficient, ref_air_density)");
    }
  }
  only_supported(t, {"turbine_type", "rotor_diameter", "hub_height", "power_thrust_table", "TSR",
                     "operation_model", "generator_efficiency", "correct_cp_ct_for_tilt",
                     "multi_dimensional_cp_ct", "power_thrust_data_file"});

  auto type = std::make_shared<FarmTurbineType>();
  type->file = type_file;
  type->name = t.map.string("turbine_type");
  type->rotor_diameter_m = t.map.number("rotor_diameter", Range::positive());
  type->hub_height_m = t.map.number("hub_height", Range::positive());
  if (type->hub_height_m <= 0.5 * type->rotor_diameter_m) {
    t.map.fail("hub_height", "expected a hub height above the rotor radius (" +
                                 num(0.5 * type->rotor_diameter_m) + " m)");
  }
  t.map.number_or("TSR", 8.0, Range::positive());  // FLORIS uses it only for wake rotation (GCH)
  // With zero yaw and a fixed-bottom tilt equal to ref_tilt, cosine-loss and simple are the same
  // curve lookup. The other operation models (derating, peak shaving, helix, ...) change it.
  t.map.choice_or("operation_model", {"cosine-loss", "simple"}, "cosine-loss");
  // FLORIS v4 reports the table's power as is; generator_efficiency is informational there.
  t.map.number_or("generator_efficiency", 1.0, {0.0, 1.0, true, false});
  if (t.map.boolean_or("correct_cp_ct_for_tilt", false)) {
    t.map.fail("correct_cp_ct_for_tilt", "expected false: floating-platform tilt is not modelled");
  }
  if (t.map.boolean_or("multi_dimensional_cp_ct", false)) {
    t.map.fail("multi_dimensional_cp_ct",
               "expected false: multidimensional power/thrust tables are not supported");
  }
  // The file of a multidimensional table: FLORIS reads it only with multi_dimensional_cp_ct.
  if (t.map.has("power_thrust_data_file")) t.map.string("power_thrust_data_file");

  const Block pt = block(t.map, "power_thrust_table");
  if (pt.map.has("thrust") && !pt.map.has("thrust_coefficient")) {
    pt.map.fail("thrust",
                "a FLORIS v3 table (Cp under power, Ct under thrust): farmsim reads the "
                "FLORIS v4 format (power in kW, thrust_coefficient)");
  }
  only_supported(pt,
                 {"wind_speed", "power", "thrust_coefficient", "ref_air_density", "ref_tilt",
                  "cosine_loss_exponent_yaw", "cosine_loss_exponent_tilt", "peak_shaving_fraction",
                  "peak_shaving_TI_threshold", "helix_a", "helix_power_b", "helix_power_c",
                  "helix_thrust_b", "helix_thrust_c", "controller_dependent_turbine_parameters"});
  auto table = std::make_shared<PowerThrustTable>();
  table->wind_speed_m_s = pt.map.numbers("wind_speed", Range::non_negative(), 2);
  const std::vector<double> power_kw = pt.map.numbers("power", Range::non_negative(), 2);
  table->thrust_coefficient = pt.map.numbers("thrust_coefficient", Range::non_negative(), 2);
  const std::size_t n = table->wind_speed_m_s.size();
  for (const char* key : {"power", "thrust_coefficient"}) {
    const std::size_t m =
        std::string(key) == "power" ? power_kw.size() : table->thrust_coefficient.size();
    if (m != n) {
      pt.map.fail(key, "expected as many values as wind_speed (" + std::to_string(n) + "), got " +
                           std::to_string(m));
    }
  }
  for (std::size_t i = 1; i < n; ++i) {
    if (!(table->wind_speed_m_s[i] > table->wind_speed_m_s[i - 1])) {
      pt.map.fail(indexed("wind_speed", i), "expected strictly increasing wind speeds, got " +
                                                num(table->wind_speed_m_s[i]) + " after " +
                                                num(table->wind_speed_m_s[i - 1]));
    }
  }
  table->power_w.reserve(n);
  for (double p : power_kw) table->power_w.push_back(p * kWattsPerKilowatt);

  LoadedType out;
  if (pt.map.has("ref_air_density")) {
    out.table_air_density_kg_m3 = pt.map.number("ref_air_density", Range::closed(0.5, 1.5));
    out.table_air_density_where = file.string() + ": " + pt.map.key_path("ref_air_density");
  }
  // The rotor's tilt of a fixed-bottom turbine (FLORIS sets every tilt to ref_tilt): it tilts the
  // empirical Gaussian wake (sigma_z0, amplitude and vertical deflection), and no other model.
  type->ref_tilt_deg = pt.map.number_or("ref_tilt", 0.0, Range::closed(-90.0, 90.0));
  // Yaw and tilt exponents act only under yaw or a tilt away from ref_tilt (neither exists
  // here); the peak-shaving and helix coefficients only under their operation models, and the
  // controller-dependent parameters only under the controller-dependent one.
  if (pt.map.has("controller_dependent_turbine_parameters")) {
    pt.map.node("controller_dependent_turbine_parameters");
  }
  for (const char* ignored :
       {"cosine_loss_exponent_yaw", "cosine_loss_exponent_tilt", "peak_shaving_fraction",
        "peak_shaving_TI_threshold", "helix_a", "helix_power_b", "helix_power_c", "helix_thrust_b",
        "helix_thrust_c"}) {
    pt.map.number_or(ignored, 0.0);
  }
  pt.map.finish();
  t.map.finish();

  type->table = std::move(table);
  out.type = std::move(type);
  return out;
}

// Loads each turbine file once, so every turbine of one type shares one FarmTurbineType.
class TypeLibrary {
 public:
  // `value` is a type name (looked up as NAME.yaml in `search`, in order) or a path relative to
  // the farm file. Errors are reported at `at.key`.
  const LoadedType& resolve(const std::string& value, const std::vector<fs::path>& search,
                            const YamlMap& at, const std::string& key) {
    if (looks_like_path(value)) {
      fs::path p(value);
      if (p.is_relative()) p = at.file().parent_path() / p;
      p = p.lexically_normal();
      if (!is_existing_file(p)) {
        at.fail(key, "expected a turbine type name or an existing turbine YAML; " +
                         printable_excerpt(p.string(), 200) + " does not exist");
      }
      return load(p, at, key);
    }
    std::vector<std::string> looked;
    for (const fs::path& dir : search) {
      const fs::path p = (dir / (value + ".yaml")).lexically_normal();
      if (is_existing_file(p)) return load(p, at, key);
      looked.push_back(dir.lexically_normal().string());
    }
    at.fail(key, "unknown turbine type '" + value + "': no " + value + ".yaml in " +
                     join(looked, " or "));
  }

  const LoadedType& inline_floris(const YAML::Node& node, const YamlMap& at,
                                  const std::string& key) {
    inline_.push_back(read_floris_turbine(node, at.file(), at.key_path(key), at.file()));
    return inline_.back();
  }

 private:
  const LoadedType& load(const fs::path& p, const YamlMap& at, const std::string& key) {
    at.refuse_file_being_read(key, p, "a turbine file");
    std::error_code ec;  // should canonicalising fail, p itself keys the cache
    fs::path canonical = fs::weakly_canonical(p, ec);
    if (ec) canonical = p;
    const auto found = by_file_.find(canonical.string());
    if (found != by_file_.end()) return found->second;

    const YAML::Node root = load_yaml_file(canonical);
    LoadedType loaded;
    if (root["rotor"]) {
      auto dynamics = std::make_shared<TurbineConfig>(load_turbine_config(canonical));
      auto type = std::make_shared<FarmTurbineType>();
      type->name = canonical.stem().string();
      type->file = canonical;
      type->rotor_diameter_m = 2.0 * dynamics->rotor.radius_m;
      type->hub_height_m = dynamics->rotor.hub_height_m;
      type->dynamics = std::move(dynamics);
      loaded.type = std::move(type);
    } else if (root["power_thrust_table"]) {
      loaded = read_floris_turbine(root, canonical, "", canonical);
    } else {
      at.fail(key,
              "expected a farmsim turbine config (with rotor:) or a FLORIS turbine YAML "
              "(with power_thrust_table:); " +
                  canonical.string() + " has neither");
    }
    return by_file_.emplace(canonical.string(), std::move(loaded)).first->second;
  }

  std::map<std::string, LoadedType> by_file_;
  // Not shared: each inline definition is its own type. A deque, because callers keep pointers.
  std::deque<LoadedType> inline_;
};

// ---------------------------------------------------------------------------------------------
// Checks common to both formats

struct Where {
  std::string air_density;                          // key of the ambient air density
  std::string reference_height;                     // key of the reference height
  std::function<std::string(std::size_t)> turbine;  // key of turbine i's position
};

void validate_farm(const FarmConfig& c, const std::vector<const LoadedType*>& types,
                   const Where& where) {
  const std::string file = c.file.string();
  // Rotors overlap (or would collide when yawed) once hubs are closer than the sum of the radii;
  // that also covers any hub inside another rotor's disc seen from any direction.
  for (std::size_t i = 0; i < c.turbines.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      const FarmTurbine& a = c.turbines[i];
      const FarmTurbine& b = c.turbines[j];
      const double d = std::hypot(a.x_m - b.x_m, a.y_m - b.y_m);
      const double min_d = 0.5 * (a.type->rotor_diameter_m + b.type->rotor_diameter_m);
      if (d < min_d) {
        throw ConfigError(
            file, where.turbine(i),
            "turbine " + std::to_string(a.id) + " at (" + num(a.x_m) + ", " + num(a.y_m) +
                ") m is " + num(d) + " m from turbine " + std::to_string(b.id) + " (" +
                where.turbine(j) + ") at (" + num(b.x_m) + ", " + num(b.y_m) +
                ") m: expected hubs at least one rotor diameter, (D_i + D_j) / 2 = " + num(min_d) +
                " m, apart so the rotors cannot overlap");
      }
    }
  }

  // -1 means "the hub height", which is one height only when every type has the same one.
  if (c.ambient.reference_height_m == -1.0) {
    std::set<double> heights;
    for (const FarmTurbine& t : c.turbines) heights.insert(t.type->hub_height_m);
    if (heights.size() > 1) {
      std::vector<std::string> h;
      for (double v : heights) h.push_back(num(v));
      throw ConfigError(file, where.reference_height,
                        "expected an explicit reference height in m: the turbines have hub "
                        "heights " +
                            join(h) + " m, and -1 (the hub height) needs them all equal");
    }
  }

  // FLORIS's cosine-loss model scales the table's wind speed by (rho / ref_air_density)^(1/3);
  // PowerThrustTable carries no reference density, so a table is only valid at its own.
  for (const LoadedType* t : types) {
    if (t->table_air_density_kg_m3 &&
        std::abs(*t->table_air_density_kg_m3 - c.ambient.air_density_kg_m3) >
            kAirDensityTolerance) {
      throw ConfigError(file, where.air_density,
                        "expected " + num(*t->table_air_density_kg_m3) +
                            " kg/m^3, the reference density of the power table of turbine type '" +
                            t->type->name + "' (" + t->table_air_density_where +
                            "): the table's air-density correction is not modelled, got " +
                            num(c.ambient.air_density_kg_m3));
    }
  }
}

std::vector<const LoadedType*> distinct(const std::vector<const LoadedType*>& per_turbine) {
  std::vector<const LoadedType*> out;
  for (const LoadedType* t : per_turbine) {
    if (std::find(out.begin(), out.end(), t) == out.end()) out.push_back(t);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// The project's farm YAML

// The wake expansion rates and their breakpoints: one more rate than breakpoints.
void check_expansion(const YamlMap& m, const std::string& rates_key,
                     const std::vector<double>& rates, const std::vector<double>& breakpoints) {
  if (rates.size() != breakpoints.size() + 1) {
    m.fail(rates_key, "expected one more wake expansion rate than breakpoints (" +
                          std::to_string(breakpoints.size()) + " breakpoints), got " +
                          std::to_string(rates.size()));
  }
}

// The empirical Gaussian, its deflection and wake-induced mixing (docs/wake_models.md maps each
// key to its FLORIS parameter); read whatever the model, so that a typo is always caught.
void read_empirical_keys(const YamlMap& w, WakeSettings& s) {
  if (w.has("emg_wake_expansion_rates")) {
    s.emg_wake_expansion_rates = w.numbers("emg_wake_expansion_rates", Range::non_negative(), 1);
  }
  if (w.has("emg_breakpoints_d")) {
    s.emg_breakpoints_d = w.numbers("emg_breakpoints_d", Range::non_negative(), 0);
  }
  check_expansion(w, "emg_wake_expansion_rates", s.emg_wake_expansion_rates, s.emg_breakpoints_d);
  s.emg_sigma_0_d = w.number_or("emg_sigma_0_d", s.emg_sigma_0_d, Range::positive());
  s.emg_smoothing_length_d =
      w.number_or("emg_smoothing_length_d", s.emg_smoothing_length_d, Range::positive());
  s.emg_mixing_gain_velocity =
      w.number_or("emg_mixing_gain_velocity", s.emg_mixing_gain_velocity, Range::non_negative());
  s.emg_horizontal_deflection_gain_d =
      w.number_or("emg_horizontal_deflection_gain_d", s.emg_horizontal_deflection_gain_d);
  s.emg_vertical_deflection_gain_d =
      w.number_or("emg_vertical_deflection_gain_d", s.emg_vertical_deflection_gain_d);
  s.emg_deflection_rate =
      w.number_or("emg_deflection_rate", s.emg_deflection_rate, Range::positive());
  s.emg_mixing_gain_deflection = w.number_or("emg_mixing_gain_deflection",
                                             s.emg_mixing_gain_deflection, Range::non_negative());
  s.wim_atmospheric_ti_gain =
      w.number_or("wim_atmospheric_ti_gain", s.wim_atmospheric_ti_gain, Range::non_negative());
}

FarmConfig load_project_farm(const YAML::Node& root, const fs::path& file) {
  const YamlMap top(root, file);
  FarmConfig c;
  c.file = file;
  c.name = top.string("name");
  top.string_or("description", "");  // free text for people
  const fs::path library = top.has("turbine_library")
                               ? top.path("turbine_library", "a folder of turbine files")
                               : (file.parent_path() / ".." / "turbines").lexically_normal();
  const std::vector<fs::path> search{library};
  TypeLibrary types;
  std::vector<const LoadedType*> per_turbine;

  const bool has_list = top.has("turbines");
  const bool has_grid = top.has("grid");
  if (has_list && has_grid) {
    top.fail("grid",
             "expected exactly one of turbines: (an explicit list) or grid: (a "
             "generator), got both");
  }
  if (!has_list && !has_grid) {
    top.fail("turbines",
             "missing: expected exactly one of turbines: (an explicit list) or "
             "grid: (a generator), got neither");
  }
  if (has_list) {
    const std::vector<YamlMap> list = top.list_of_maps("turbines");
    if (list.empty()) top.fail("turbines", "expected at least one turbine (the layout is empty)");
    for (const YamlMap& m : list) {
      const LoadedType& t = types.resolve(m.string("type"), search, m, "type");
      FarmTurbine ft;
      ft.id = static_cast<int>(c.turbines.size()) + 1;
      ft.x_m = m.number("x_m");
      ft.y_m = m.number("y_m");
      ft.type = t.type;
      m.finish();
      c.turbines.push_back(ft);
      per_turbine.push_back(&t);
    }
  } else {
    const YamlMap g = top.map("grid");
    const LoadedType& t = types.resolve(g.string("type"), search, g, "type");
    const int rows = g.integer("rows", 1, kMaxGridRowsOrColumns);
    const int columns = g.integer("columns", 1, kMaxGridRowsOrColumns);
    const double d = t.type->rotor_diameter_m;
    double spacing_m[2] = {0, 0};
    const char* spacing_keys[2] = {"spacing_x_d", "spacing_y_d"};
    for (int k = 0; k < 2; ++k) {
      const double s = g.number(spacing_keys[k], Range::positive());
      if (s < 1.0) {
        g.fail(spacing_keys[k],
               "expected at least 1 rotor diameter so neighbouring rotors "
               "cannot overlap, got " +
                   num(s));
      }
      spacing_m[k] = s * d;
    }
    const double x0 = g.number_or("origin_x_m", 0.0);
    const double y0 = g.number_or("origin_y_m", 0.0);
    g.finish();
    // Row-major: a row runs along x (one y), rows are stacked along y.
    for (int r = 0; r < rows; ++r) {
      for (int col = 0; col < columns; ++col) {
        FarmTurbine ft;
        ft.id = static_cast<int>(c.turbines.size()) + 1;
        ft.x_m = x0 + col * spacing_m[0];
        ft.y_m = y0 + r * spacing_m[1];
        ft.type = t.type;
        c.turbines.push_back(ft);
        per_turbine.push_back(&t);
      }
    }
  }

  const YamlMap a = top.map("ambient");
  c.ambient.wind_speed_m_s = a.number("wind_speed_m_s", {0.0, 100.0, true, false});
  c.ambient.direction_deg = a.number("direction_deg", {0.0, 360.0, false, true});
  c.ambient.turbulence_intensity = a.number("turbulence_intensity", Range::closed(0.0, 0.5));
  c.ambient.shear_exponent = a.number_or("shear_exponent", 0.0, Range::closed(0.0, 1.0));
  c.ambient.reference_height_m = reference_height(a, "reference_height_m", -1.0);
  c.ambient.air_density_kg_m3 = a.number_or("air_density_kg_m3", 1.225, Range::closed(0.5, 1.5));
  a.finish();

  const YamlMap w = top.map("wake");
  WakeSettings& s = c.wake;
  s.velocity_model = w.choice("velocity_model", {"gauss", "jensen", "empirical_gauss"});
  s.combination_model = w.choice_or("combination_model", {"sosfs"}, s.combination_model);
  const bool empirical = s.velocity_model == "empirical_gauss";
  if (empirical) {
    s.turbulence_model =
        w.choice_or("turbulence_model", {"wake_induced_mixing"}, "wake_induced_mixing");
  } else {
    s.turbulence_model = w.choice_or("turbulence_model", {"crespo_hernandez"}, s.turbulence_model);
  }
  s.rotor_grid = w.choice_or("rotor_grid", {"turbine_grid", "turbine_cubature_grid"}, s.rotor_grid);
  s.rotor_points =
      w.integer_or("rotor_points", s.rotor_points, 1,
                   s.rotor_grid == "turbine_cubature_grid" ? kMaxCubaturePoints : kMaxRotorPoints);
  read_empirical_keys(w, s);
  const double tilt_deg = w.number_or("rotor_tilt_deg", 0.0, Range::closed(-90.0, 90.0));
  s.gauss_alpha = w.number_or("gauss_alpha", s.gauss_alpha, Range::positive());
  s.gauss_beta = w.number_or("gauss_beta", s.gauss_beta, Range::positive());
  s.gauss_ka = w.number_or("gauss_ka", s.gauss_ka, Range::non_negative());
  s.gauss_kb = w.number_or("gauss_kb", s.gauss_kb, Range::non_negative());
  s.jensen_we = w.number_or("jensen_we", s.jensen_we, Range::positive());
  s.ch_initial = w.number_or("ch_initial", s.ch_initial);
  s.ch_constant = w.number_or("ch_constant", s.ch_constant, Range::positive());
  s.ch_ai = w.number_or("ch_ai", s.ch_ai);
  // Negative, so the added turbulence decays downstream.
  s.ch_downstream = w.number_or("ch_downstream", s.ch_downstream, {-kInf, 0.0, false, true});
  w.finish();
  top.finish();
  s.rotor_tilt_deg.assign(c.turbines.size(), tilt_deg);

  validate_farm(c, distinct(per_turbine),
                {"ambient.air_density_kg_m3", "ambient.reference_height_m", [&](std::size_t i) {
                   return has_list ? indexed("turbines", i)
                                   : "grid (turbine " + std::to_string(i + 1) + ")";
                 }});
  return c;
}

// ---------------------------------------------------------------------------------------------
// FLORIS v4 input YAML

void read_floris_wake(const Block& wake, const fs::path& file, WakeSettings& s) {
  only_supported(wake, {"model_strings", "enable_secondary_steering", "enable_yaw_added_recovery",
                        "enable_transverse_velocities", "enable_active_wake_mixing",
                        "wake_deflection_parameters", "wake_velocity_parameters",
                        "wake_turbulence_parameters"});
  const YamlMap& w = wake.map;
  bool empirical = false;
  {
    const Block ms = block(w, "model_strings");
    only_supported(ms,
                   {"velocity_model", "deflection_model", "combination_model", "turbulence_model"});
    s.velocity_model = ms.map.choice("velocity_model", {"gauss", "jensen", "empirical_gauss"});
    empirical = s.velocity_model == "empirical_gauss";
    // FLORIS's empirical solver calls the empirical deflection and mixing models (with their
    // mixing terms and gains); its sequential solver the others. So they come as a set.
    if (empirical) {
      ms.map.choice_or("deflection_model", {"empirical_gauss"}, "empirical_gauss");
      s.turbulence_model =
          ms.map.choice_or("turbulence_model", {"wake_induced_mixing"}, "wake_induced_mixing");
    } else {
      // Every deflection model gives zero deflection at zero yaw, and there is no yaw here.
      ms.map.choice_or("deflection_model", {"gauss", "jimenez", "none"}, "gauss");
      s.turbulence_model =
          ms.map.choice_or("turbulence_model", {"crespo_hernandez"}, "crespo_hernandez");
    }
    s.combination_model = ms.map.choice_or("combination_model", {"sosfs"}, "sosfs");
    ms.map.finish();
  }

  // FLORIS's default (GCH) switches these on, so rejecting them would reject most real FLORIS
  // files. At zero yaw only the wake-rotation part of the transverse velocities acts, worth
  // ~0.5 % of a waked turbine's power (docs/wake_models.md), so the file runs as FLORIS "gauss"
  // with a warning rather than failing.
  std::vector<std::string> gch_on;
  for (const char* flag :
       {"enable_secondary_steering", "enable_yaw_added_recovery", "enable_transverse_velocities"}) {
    if (!w.boolean_or(flag, false)) continue;
    // The empirical model: yaw-added mixing is nil at zero yaw; FLORIS itself refuses the others
    // with this model.
    if (empirical && std::string(flag) == "enable_yaw_added_recovery") continue;
    if (empirical) {
      w.fail(flag,
             "expected false with velocity_model empirical_gauss (FLORIS's empirical solver "
             "does not implement it either)");
    }
    gch_on.push_back(w.key_path(flag));
  }
  if (!gch_on.empty()) {
    spdlog::warn(
        "{}: {} true: the Gauss-Curl-Hybrid extras are not modelled; running FLORIS "
        "\"gauss\" (at zero yaw this differs from GCH by ~0.5 % in waked power)",
        file.string(), join(gch_on));
  }
  if (w.boolean_or("enable_active_wake_mixing", false)) {
    w.fail("enable_active_wake_mixing", "expected false: active wake mixing is not modelled");
  }
  if (const auto dp = optional_block(w, "wake_deflection_parameters")) {
    // Deflection is zero without yaw, except the empirical model's vertical one (rotor tilt).
    if (const auto e = empirical ? optional_block(dp->map, "empirical_gauss") : std::nullopt) {
      only_supported(*e, {"horizontal_deflection_gain_D", "vertical_deflection_gain_D",
                          "deflection_rate", "mixing_gain_deflection", "yaw_added_mixing_gain"});
      s.emg_horizontal_deflection_gain_d =
          e->map.number_or("horizontal_deflection_gain_D", s.emg_horizontal_deflection_gain_d);
      s.emg_vertical_deflection_gain_d =
          e->map.number_or("vertical_deflection_gain_D", s.emg_vertical_deflection_gain_d);
      s.emg_deflection_rate =
          e->map.number_or("deflection_rate", s.emg_deflection_rate, Range::positive());
      s.emg_mixing_gain_deflection = e->map.number_or(
          "mixing_gain_deflection", s.emg_mixing_gain_deflection, Range::non_negative());
      e->map.number_or("yaw_added_mixing_gain", 0.0);  // acts only under yaw
      e->map.finish();
    }
    for (auto it = dp->node.begin(); it != dp->node.end(); ++it) {
      const std::string key = it->first.as<std::string>();
      if (!(empirical && key == "empirical_gauss")) dp->map.node(key);
    }
    dp->map.finish();
  }

  // FLORIS allows parameter blocks for models that are not selected; those are ignored.
  if (const auto vp = optional_block(w, "wake_velocity_parameters")) {
    only_supported(
        *vp, {"gauss", "jensen", "cc", "turbopark", "turboparkgauss", "empirical_gauss", "none"});
    if (const auto g = optional_block(vp->map, "gauss")) {
      only_supported(*g, {"alpha", "beta", "ka", "kb"});
      s.gauss_alpha = g->map.number_or("alpha", s.gauss_alpha, Range::positive());
      s.gauss_beta = g->map.number_or("beta", s.gauss_beta, Range::positive());
      s.gauss_ka = g->map.number_or("ka", s.gauss_ka, Range::non_negative());
      s.gauss_kb = g->map.number_or("kb", s.gauss_kb, Range::non_negative());
      g->map.finish();
    }
    if (const auto j = optional_block(vp->map, "jensen")) {
      only_supported(*j, {"we"});
      s.jensen_we = j->map.number_or("we", s.jensen_we, Range::positive());
      j->map.finish();
    }
    if (const auto e = empirical ? optional_block(vp->map, "empirical_gauss") : std::nullopt) {
      only_supported(*e,
                     {"wake_expansion_rates", "breakpoints_D", "sigma_0_D", "smoothing_length_D",
                      "mixing_gain_velocity", "awc_mode", "awc_wake_exp", "awc_wake_denominator"});
      if (e->map.has("wake_expansion_rates")) {
        s.emg_wake_expansion_rates =
            e->map.numbers("wake_expansion_rates", Range::non_negative(), 1);
      }
      if (e->map.has("breakpoints_D")) {
        s.emg_breakpoints_d = e->map.numbers("breakpoints_D", Range::non_negative(), 0);
      }
      check_expansion(e->map, "wake_expansion_rates", s.emg_wake_expansion_rates,
                      s.emg_breakpoints_d);
      s.emg_sigma_0_d = e->map.number_or("sigma_0_D", s.emg_sigma_0_d, Range::positive());
      s.emg_smoothing_length_d =
          e->map.number_or("smoothing_length_D", s.emg_smoothing_length_d, Range::positive());
      s.emg_mixing_gain_velocity = e->map.number_or(
          "mixing_gain_velocity", s.emg_mixing_gain_velocity, Range::non_negative());
      // Active wake control: only "baseline" (none) is modelled; its constants act only with it.
      e->map.choice_or("awc_mode", {"baseline"}, "baseline");
      e->map.number_or("awc_wake_exp", 1.2);
      e->map.number_or("awc_wake_denominator", 400.0);
      e->map.finish();
    }
    for (const char* inactive : {"cc", "turbopark", "turboparkgauss", "empirical_gauss", "none"}) {
      if (vp->map.has(inactive) && !(empirical && std::string(inactive) == "empirical_gauss")) {
        vp->map.node(inactive);
      }
    }
    vp->map.finish();
  }
  if (const auto tp = optional_block(w, "wake_turbulence_parameters")) {
    only_supported(*tp, {"crespo_hernandez", "wake_induced_mixing", "none"});
    if (const auto ch = optional_block(tp->map, "crespo_hernandez")) {
      only_supported(*ch, {"initial", "constant", "ai", "downstream"});
      s.ch_initial = ch->map.number_or("initial", s.ch_initial);
      s.ch_constant = ch->map.number_or("constant", s.ch_constant, Range::positive());
      s.ch_ai = ch->map.number_or("ai", s.ch_ai);
      s.ch_downstream = ch->map.number_or("downstream", s.ch_downstream, {-kInf, 0.0, false, true});
      ch->map.finish();
    }
    if (const auto m = empirical ? optional_block(tp->map, "wake_induced_mixing") : std::nullopt) {
      only_supported(*m, {"atmospheric_ti_gain"});
      s.wim_atmospheric_ti_gain =
          m->map.number_or("atmospheric_ti_gain", s.wim_atmospheric_ti_gain, Range::non_negative());
      m->map.finish();
    }
    for (const char* inactive : {"wake_induced_mixing", "none"}) {
      if (tp->map.has(inactive) && !(empirical && std::string(inactive) == "wake_induced_mixing")) {
        tp->map.node(inactive);
      }
    }
    tp->map.finish();
  }
  w.finish();
}

FarmConfig load_floris_farm(const YAML::Node& root, const fs::path& file) {
  const Block top{root, YamlMap(root, file)};
  only_supported(top, {"name", "description", "floris_version", "logging", "farm", "flow_field",
                       "wake", "solver"});
  FarmConfig c;
  c.file = file;
  c.name = top.map.string_or("name", file.stem().string());
  for (const char* informational : {"description", "floris_version", "logging"}) {
    if (top.map.has(informational)) top.map.node(informational);
  }

  // farm
  const Block farm = block(top.map, "farm");
  only_supported(farm, {"layout_x", "layout_y", "turbine_type", "turbine_library_path"});
  const YamlMap& f = farm.map;
  {
    const YAML::Node lx = f.node("layout_x");
    if (lx.IsSequence() && lx.size() == 0) {
      f.fail("layout_x", "expected at least one turbine position (the layout is empty)");
    }
  }
  const std::vector<double> xs = f.numbers("layout_x");
  const std::vector<double> ys = f.numbers("layout_y", {}, 0);
  if (ys.size() != xs.size()) {
    f.fail("layout_y", "expected as many positions as " + f.key_path("layout_x") + " (" +
                           std::to_string(xs.size()) + "), got " + std::to_string(ys.size()));
  }
  const fs::path here = file.parent_path();
  // A library the file names must exist: falling back to another folder would load a turbine
  // of the same name from elsewhere, a different answer without a word.
  if (f.has("turbine_library_path") &&
      !is_existing_folder(f.path("turbine_library_path", "a folder of FLORIS turbine files")))
    f.fail(
        "turbine_library_path",
        "expected an existing folder of turbine YAMLs, got " +
            printable_excerpt(
                f.path("turbine_library_path", "a folder of FLORIS turbine files").string(), 200));
  const std::vector<fs::path> search{
      f.has("turbine_library_path")
          ? f.path("turbine_library_path", "a folder of FLORIS turbine files")
          : here / "floris_turbines",
      (here / ".." / "turbines").lexically_normal()};
  const YAML::Node tt = f.node("turbine_type");
  if (!tt.IsSequence() || (tt.size() != 1 && tt.size() != xs.size())) {
    f.fail("turbine_type", "expected a list of 1 turbine type (for every turbine) or of " +
                               std::to_string(xs.size()) + " (one per turbine)");
  }
  TypeLibrary types;
  std::vector<const LoadedType*> listed;
  for (std::size_t k = 0; k < tt.size(); ++k) {
    const std::string key = indexed("turbine_type", k);
    if (tt[k].IsMap()) {
      listed.push_back(&types.inline_floris(tt[k], f, key));
    } else if (tt[k].IsScalar() && !tt[k].Scalar().empty()) {
      listed.push_back(&types.resolve(tt[k].Scalar(), search, f, key));
    } else {
      f.fail(key,
             "expected a turbine type name, a path to a turbine YAML, or an inline FLORIS "
             "turbine definition");
    }
  }
  f.finish();
  std::vector<const LoadedType*> per_turbine;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const LoadedType* t = listed[listed.size() == 1 ? 0 : i];
    FarmTurbine ft;
    ft.id = static_cast<int>(i) + 1;
    ft.x_m = xs[i];
    ft.y_m = ys[i];
    ft.type = t->type;
    c.turbines.push_back(ft);
    per_turbine.push_back(t);
  }

  // flow_field
  const Block flow = block(top.map, "flow_field");
  // multidim_conditions select among multidimensional tables, which are rejected above.
  only_supported(
      flow, {"wind_speeds", "wind_directions", "turbulence_intensities", "wind_shear", "wind_veer",
             "reference_wind_height", "air_density", "multidim_conditions"});
  const YamlMap& ff = flow.map;
  c.ambient.wind_speed_m_s = single_condition(ff, "wind_speeds", {0.0, 100.0, true, false});
  c.ambient.direction_deg = single_condition(ff, "wind_directions", {0.0, 360.0, false, true});
  c.ambient.turbulence_intensity =
      single_condition(ff, "turbulence_intensities", Range::closed(0.0, 0.5));
  c.ambient.shear_exponent = ff.number("wind_shear", Range::closed(0.0, 1.0));
  if (ff.number("wind_veer") != 0.0) ff.fail("wind_veer", "expected 0: wind veer is not modelled");
  c.ambient.reference_height_m = reference_height(ff, "reference_wind_height", std::nullopt);
  c.ambient.air_density_kg_m3 = ff.number("air_density", Range::closed(0.5, 1.5));
  if (ff.has("multidim_conditions")) ff.node("multidim_conditions");
  ff.finish();

  // wake
  read_floris_wake(block(top.map, "wake"), file, c.wake);

  // solver
  if (const auto solver = optional_block(top.map, "solver")) {
    // The type first: other solvers bring their own keys, and the type is the real problem.
    c.wake.rotor_grid = solver->map.choice("type", {"turbine_grid", "turbine_cubature_grid"});
    only_supported(*solver, {"type", "turbine_grid_points"});
    c.wake.rotor_points = solver->map.integer_or(
        "turbine_grid_points", c.wake.rotor_points, 1,
        c.wake.rotor_grid == "turbine_cubature_grid" ? kMaxCubaturePoints : kMaxRotorPoints);
    solver->map.finish();
  }
  top.map.finish();
  c.wake.rotor_tilt_deg.clear();
  for (const FarmTurbine& t : c.turbines) c.wake.rotor_tilt_deg.push_back(t.type->ref_tilt_deg);

  validate_farm(c, distinct(per_turbine),
                {"flow_field.air_density", "flow_field.reference_wind_height",
                 [](std::size_t i) { return indexed("farm.layout_x", i); }});
  return c;
}

}  // namespace

FarmConfig load_farm_config(const std::filesystem::path& file) {
  const YAML::Node root = load_yaml_file(file);
  const bool farm = static_cast<bool>(root["farm"]);
  const bool flow = static_cast<bool>(root["flow_field"]);
  if (farm && flow) return load_floris_farm(root, file);
  if (farm || flow) {
    throw ConfigError(file.string(), farm ? "flow_field" : "farm",
                      "missing: a FLORIS input has both farm: and flow_field:");
  }
  return load_project_farm(root, file);
}

}  // namespace farm::core
