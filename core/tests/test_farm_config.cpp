// Farm layouts from the project's farm YAML and from FLORIS v4 input files: the shipped farms,
// the grid generator, type resolution and sharing, the FLORIS reader's accepted and rejected
// features, and one ConfigError per kind of invalid farm (file, key path and expectation).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/config/config_error.h"
#include "core/farm/farm_config.h"
#include "scratch_dir.h"

namespace farm::core {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

constexpr double kDtuDiameterM = 178.4;  // 2 x 89.2 m, configs/turbines/dtu10mw.yaml
constexpr double kNrelDiameterM = 126.0;
constexpr double kTol = 1e-9;

fs::path configs() {
  return fs::path(FARM_SOURCE_DIR) / "configs";
}
fs::path our_turbines() {
  return configs() / "turbines";
}
fs::path floris_turbines() {
  return configs() / "farms" / "floris_turbines";
}

fs::path write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
  return file;
}

// Replaces the one occurrence of `from`; a template that drifted from its edits fails the test
// instead of silently testing the unedited file.
std::string edit(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  if (pos == std::string::npos || text.find(from, pos + 1) != std::string::npos) {
    ADD_FAILURE() << "'" << from << "' is not in the template exactly once";
    return text;
  }
  return text.replace(pos, from.size(), to);
}

// A valid project farm: three DTU 10 MW at 7 D.
std::string project_farm() {
  return "name: test_row3\n"
         "turbine_library: " +
         our_turbines().string() +
         "\n"
         "turbines:\n"
         "  - {type: dtu10mw, x_m: 0.0, y_m: 0.0}\n"
         "  - {type: dtu10mw, x_m: 1248.8, y_m: 0.0}\n"
         "  - {type: dtu10mw, x_m: 2497.6, y_m: 0.0}\n"
         "ambient: {wind_speed_m_s: 9.0, direction_deg: 270.0, turbulence_intensity: 0.06}\n"
         "wake: {velocity_model: gauss}\n";
}

std::string project_grid(const std::string& grid) {
  return "name: test_grid\n"
         "turbine_library: " +
         our_turbines().string() +
         "\n"
         "grid: " +
         grid +
         "\n"
         "ambient: {wind_speed_m_s: 9.0, direction_deg: 270.0, turbulence_intensity: 0.06}\n"
         "wake: {velocity_model: gauss}\n";
}

// A valid FLORIS v4 input: the same three DTU 10 MW, with our FLORIS DTU 10 MW table.
std::string floris_farm() {
  return "name: test_floris\n"
         "farm:\n"
         "  layout_x: [0.0, 1248.8, 2497.6]\n"
         "  layout_y: [0.0, 0.0, 0.0]\n"
         "  turbine_type: [dtu10mw]\n"
         "  turbine_library_path: " +
         floris_turbines().string() +
         "\n"
         "flow_field:\n"
         "  wind_speeds: [9.0]\n"
         "  wind_directions: [270.0]\n"
         "  turbulence_intensities: [0.06]\n"
         "  wind_shear: 0.12\n"
         "  wind_veer: 0.0\n"
         "  reference_wind_height: -1\n"
         "  air_density: 1.225\n"
         "wake:\n"
         "  model_strings:\n"
         "    velocity_model: gauss\n"
         "    deflection_model: gauss\n"
         "    combination_model: sosfs\n"
         "    turbulence_model: crespo_hernandez\n"
         "  enable_secondary_steering: false\n"
         "  enable_yaw_added_recovery: false\n"
         "  enable_transverse_velocities: false\n"
         "solver:\n"
         "  type: turbine_grid\n"
         "  turbine_grid_points: 3\n";
}

// A small FLORIS v4 turbine.
std::string floris_turbine(const std::string& name, double diameter_m, double hub_height_m) {
  std::ostringstream s;
  s << "turbine_type: " << name << "\n"
    << "rotor_diameter: " << diameter_m << "\n"
    << "hub_height: " << hub_height_m << "\n"
    << "TSR: 8.0\n"
    << "operation_model: cosine-loss\n"
    << "power_thrust_table:\n"
    << "  ref_air_density: 1.225\n"
    << "  ref_tilt: 5.0\n"
    << "  cosine_loss_exponent_yaw: 1.88\n"
    << "  cosine_loss_exponent_tilt: 1.88\n"
    << "  wind_speed: [3.0, 10.0, 25.0]\n"
    << "  power: [10.0, 3000.0, 3000.0]\n"
    << "  thrust_coefficient: [0.9, 0.8, 0.1]\n";
  return s.str();
}

// The file must be rejected with a ConfigError naming `named_file` (the farm file unless the
// error is inside a turbine file) and containing every one of `parts`.
void expect_config_error(const fs::path& file, const std::vector<std::string>& parts,
                         const fs::path& named_file = {}) {
  try {
    load_farm_config(file);
    ADD_FAILURE() << file << " loaded, expected a ConfigError containing " << parts.front();
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_THAT(msg, HasSubstr((named_file.empty() ? file : named_file).string()));
    for (const std::string& p : parts) EXPECT_THAT(msg, HasSubstr(p));
  }
}

// ---------------------------------------------------------------------------------------------
// Shipped farms

TEST(FarmConfigShipped, Row5At7DiametersIsFiveDtu10mwAlongX) {
  const FarmConfig c = load_farm_config(configs() / "farms" / "row5_7d.yaml");
  EXPECT_EQ(c.name, "row5_7d");
  ASSERT_EQ(c.turbines.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    const FarmTurbine& t = c.turbines[i];
    EXPECT_EQ(t.id, static_cast<int>(i) + 1);
    EXPECT_NEAR(t.x_m, 7.0 * kDtuDiameterM * static_cast<double>(i), kTol);
    EXPECT_EQ(t.y_m, 0.0);
    ASSERT_TRUE(t.type);
    EXPECT_EQ(t.type, c.turbines[0].type) << "one type file gives one shared type";
  }
  const FarmTurbineType& type = *c.turbines[0].type;
  EXPECT_EQ(type.name, "dtu10mw");
  EXPECT_DOUBLE_EQ(type.rotor_diameter_m, kDtuDiameterM);
  EXPECT_DOUBLE_EQ(type.hub_height_m, 119.0);
  ASSERT_TRUE(type.dynamics);
  EXPECT_DOUBLE_EQ(type.dynamics->generator.rated_power_w, 10.0e6);
  EXPECT_FALSE(type.table);
  EXPECT_EQ(type.file, fs::weakly_canonical(our_turbines() / "dtu10mw.yaml"));
  EXPECT_DOUBLE_EQ(c.ambient.wind_speed_m_s, 9.0);
  EXPECT_DOUBLE_EQ(c.ambient.direction_deg, 270.0);
  EXPECT_DOUBLE_EQ(c.ambient.turbulence_intensity, 0.06);
  EXPECT_EQ(c.wake.velocity_model, "gauss");
  EXPECT_EQ(c.wake.rotor_points, 3);
}

TEST(FarmConfigShipped, Grid3x3At5DiametersIsNineDtu10mw) {
  const FarmConfig c = load_farm_config(configs() / "farms" / "grid3x3_5d.yaml");
  EXPECT_EQ(c.name, "grid3x3_5d");
  ASSERT_EQ(c.turbines.size(), 9u);
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 3; ++col) {
      const FarmTurbine& t = c.turbines[static_cast<std::size_t>(3 * r + col)];
      EXPECT_EQ(t.id, 3 * r + col + 1);
      EXPECT_NEAR(t.x_m, 5.0 * kDtuDiameterM * col, kTol);
      EXPECT_NEAR(t.y_m, 5.0 * kDtuDiameterM * r, kTol);
      EXPECT_EQ(t.type, c.turbines[0].type);
    }
  }
  EXPECT_DOUBLE_EQ(c.turbines[0].type->rotor_diameter_m, kDtuDiameterM);
  EXPECT_DOUBLE_EQ(c.ambient.wind_speed_m_s, 9.0);
  EXPECT_DOUBLE_EQ(c.ambient.direction_deg, 270.0);
  EXPECT_DOUBLE_EQ(c.ambient.turbulence_intensity, 0.05);
  EXPECT_EQ(c.wake.velocity_model, "gauss");
}

TEST(FarmConfigShipped, FlorisExampleHasRow5PositionsAndItsTable) {
  const FarmConfig row = load_farm_config(configs() / "farms" / "row5_7d.yaml");
  const FarmConfig c = load_farm_config(configs() / "farms" / "floris_row3_dtu10mw.yaml");
  EXPECT_EQ(c.name, "floris_row3_dtu10mw");
  ASSERT_EQ(c.turbines.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(c.turbines[i].id, static_cast<int>(i) + 1);
    EXPECT_NEAR(c.turbines[i].x_m, row.turbines[i].x_m, kTol);
    EXPECT_NEAR(c.turbines[i].y_m, row.turbines[i].y_m, kTol);
    EXPECT_EQ(c.turbines[i].type, c.turbines[0].type);
  }
  const FarmTurbineType& type = *c.turbines[0].type;
  EXPECT_EQ(type.name, "dtu10mw");
  EXPECT_EQ(type.file, fs::weakly_canonical(floris_turbines() / "dtu10mw.yaml"));
  EXPECT_DOUBLE_EQ(type.rotor_diameter_m, row.turbines[0].type->rotor_diameter_m);
  EXPECT_DOUBLE_EQ(type.hub_height_m, 119.0);
  EXPECT_FALSE(type.dynamics);
  ASSERT_TRUE(type.table);
  ASSERT_EQ(type.table->wind_speed_m_s.size(), 22u);
  EXPECT_DOUBLE_EQ(type.table->wind_speed_m_s.front(), 4.0);
  EXPECT_DOUBLE_EQ(type.table->wind_speed_m_s.back(), 25.0);
  EXPECT_DOUBLE_EQ(type.table->power_w[5], 4993.1e3);  // 9 m/s, W
  EXPECT_DOUBLE_EQ(type.table->thrust_coefficient[5], 0.814);

  EXPECT_DOUBLE_EQ(c.ambient.wind_speed_m_s, 9.0);
  EXPECT_DOUBLE_EQ(c.ambient.direction_deg, 270.0);
  EXPECT_DOUBLE_EQ(c.ambient.turbulence_intensity, 0.06);
  EXPECT_DOUBLE_EQ(c.ambient.shear_exponent, 0.0);
  EXPECT_DOUBLE_EQ(c.ambient.reference_height_m, -1.0);
  EXPECT_DOUBLE_EQ(c.ambient.air_density_kg_m3, 1.225);
  EXPECT_EQ(c.wake.velocity_model, "gauss");
  EXPECT_EQ(c.wake.combination_model, "sosfs");
  EXPECT_EQ(c.wake.turbulence_model, "crespo_hernandez");
  EXPECT_EQ(c.wake.rotor_points, 3);
  EXPECT_DOUBLE_EQ(c.wake.ch_constant, 0.5);
  EXPECT_DOUBLE_EQ(c.wake.ch_downstream, -0.32);
}

// The FLORIS DTU 10 MW is the PyWake CSV's electrical power (kW -> W) and Ct, row for row.
TEST(FarmConfigShipped, FlorisDtu10mwTableIsThePyWakeElectricalCurve) {
  std::ifstream csv(fs::path(FARM_SOURCE_DIR) / "tests" / "data" / "pywake" /
                    "DTU10MW_power_ct_curve_PyWake.csv");
  ASSERT_TRUE(csv) << "tests/data/pywake/DTU10MW_power_ct_curve_PyWake.csv missing";
  const FarmConfig c = load_farm_config(configs() / "farms" / "floris_row3_dtu10mw.yaml");
  const PowerThrustTable& table = *c.turbines[0].type->table;
  std::size_t row = 0;
  bool header = false;
  for (std::string line; std::getline(csv, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      EXPECT_EQ(line, "wind_mps,power_mech_kW,power_elec_kW,ct");
      header = true;
      continue;
    }
    std::istringstream in(line);
    double ws = 0, mech = 0, elec = 0, ct = 0;
    char comma = 0;
    in >> ws >> comma >> mech >> comma >> elec >> comma >> ct;
    ASSERT_LT(row, table.wind_speed_m_s.size());
    EXPECT_DOUBLE_EQ(table.wind_speed_m_s[row], ws);
    EXPECT_NEAR(table.power_w[row], elec * 1e3, 1e-6) << "at " << ws << " m/s";
    EXPECT_DOUBLE_EQ(table.thrust_coefficient[row], ct);
    ++row;
  }
  EXPECT_EQ(row, table.wind_speed_m_s.size());
}

// ---------------------------------------------------------------------------------------------
// Grid generator and types

TEST(FarmConfigGrid, IdsAreRowMajorWithRowsStackedAlongY) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  const fs::path f =
      write(dir / "grid.yaml", project_grid("{type: nrel5mw, rows: 2, columns: 3, spacing_x_d: 7, "
                                            "spacing_y_d: 4, origin_x_m: 100, origin_y_m: -50}"));
  const FarmConfig c = load_farm_config(f);
  ASSERT_EQ(c.turbines.size(), 6u);
  const double expected[6][3] = {
      {1, 100.0, -50.0},
      {2, 100.0 + 7 * kNrelDiameterM, -50.0},
      {3, 100.0 + 14 * kNrelDiameterM, -50.0},
      {4, 100.0, -50.0 + 4 * kNrelDiameterM},
      {5, 100.0 + 7 * kNrelDiameterM, -50.0 + 4 * kNrelDiameterM},
      {6, 100.0 + 14 * kNrelDiameterM, -50.0 + 4 * kNrelDiameterM},
  };
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(c.turbines[i].id, static_cast<int>(expected[i][0]));
    EXPECT_NEAR(c.turbines[i].x_m, expected[i][1], kTol) << "turbine " << i + 1;
    EXPECT_NEAR(c.turbines[i].y_m, expected[i][2], kTol) << "turbine " << i + 1;
    EXPECT_EQ(c.turbines[i].type, c.turbines[0].type);
  }
  EXPECT_EQ(c.turbines[0].type->name, "nrel5mw");
  EXPECT_DOUBLE_EQ(c.turbines[0].type->rotor_diameter_m, kNrelDiameterM);
  EXPECT_DOUBLE_EQ(c.turbines[0].type->hub_height_m, 90.0);
}

TEST(FarmConfigGrid, OriginDefaultsToZero) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  const fs::path f = write(dir / "grid.yaml", project_grid("{type: dtu10mw, rows: 1, columns: 2, "
                                                           "spacing_x_d: 5, spacing_y_d: 5}"));
  const FarmConfig c = load_farm_config(f);
  ASSERT_EQ(c.turbines.size(), 2u);
  EXPECT_EQ(c.turbines[0].x_m, 0.0);
  EXPECT_EQ(c.turbines[0].y_m, 0.0);
  EXPECT_NEAR(c.turbines[1].x_m, 5 * kDtuDiameterM, kTol);
}

TEST(FarmConfigTypes, EachTypeFileIsLoadedOnceAndShared) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  // The same file by name and by absolute path; a second type in between.
  const std::string text =
      edit(edit(project_farm(), "{type: dtu10mw, x_m: 1248.8", "{type: nrel5mw, x_m: 1248.8"),
           "{type: dtu10mw, x_m: 2497.6",
           "{type: " + (our_turbines() / "dtu10mw.yaml").string() + ", x_m: 2497.6");
  const FarmConfig c = load_farm_config(
      write(dir / "mixed.yaml", edit(text, "turbulence_intensity: 0.06}",
                                     "turbulence_intensity: 0.06, reference_height_m: 100}")));
  ASSERT_EQ(c.turbines.size(), 3u);
  EXPECT_EQ(c.turbines[0].type, c.turbines[2].type);
  EXPECT_NE(c.turbines[0].type, c.turbines[1].type);
  EXPECT_EQ(c.turbines[0].type->dynamics, c.turbines[2].type->dynamics);
  EXPECT_EQ(c.turbines[1].type->name, "nrel5mw");
  EXPECT_DOUBLE_EQ(c.turbines[1].type->rotor_diameter_m, kNrelDiameterM);
}

TEST(FarmConfigTypes, ProjectFarmTypeMayBeAFlorisTurbineYaml) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  write(dir / "turbines" / "small.yaml", floris_turbine("small_3MW", 100.0, 80.0));
  // A relative path resolves against the farm file.
  const std::string text =
      "name: t\n"
      "turbines:\n"
      "  - {type: turbines/small.yaml, x_m: 0, y_m: 0}\n"
      "  - {type: turbines/small.yaml, x_m: 0, y_m: 500}\n"
      "ambient: {wind_speed_m_s: 8, direction_deg: 0, turbulence_intensity: 0.1}\n"
      "wake: {velocity_model: jensen, rotor_points: 5, jensen_we: 0.07}\n";
  const FarmConfig c = load_farm_config(write(dir / "farm.yaml", text));
  ASSERT_EQ(c.turbines.size(), 2u);
  const FarmTurbineType& type = *c.turbines[0].type;
  EXPECT_EQ(c.turbines[1].type, c.turbines[0].type);
  EXPECT_EQ(type.name, "small_3MW");
  EXPECT_DOUBLE_EQ(type.rotor_diameter_m, 100.0);
  EXPECT_DOUBLE_EQ(type.hub_height_m, 80.0);
  EXPECT_FALSE(type.dynamics);
  ASSERT_TRUE(type.table);
  EXPECT_EQ(type.table->power_w, (std::vector<double>{10e3, 3000e3, 3000e3}));
  EXPECT_EQ(c.wake.velocity_model, "jensen");
  EXPECT_EQ(c.wake.rotor_points, 5);
  EXPECT_DOUBLE_EQ(c.wake.jensen_we, 0.07);
  EXPECT_DOUBLE_EQ(c.ambient.direction_deg, 0.0);
}

TEST(FarmConfigTypes, ProjectWakeConstantsAndAmbientDefaults) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  const std::string text = edit(project_farm(), "wake: {velocity_model: gauss}",
                                "wake: {velocity_model: gauss, gauss_alpha: 0.6, gauss_beta: 0.08,"
                                " gauss_ka: 0.3, gauss_kb: 0.005, ch_initial: 0.0325,"
                                " ch_constant: 0.73, ch_ai: 0.8325, ch_downstream: -0.3}");
  const FarmConfig c = load_farm_config(write(dir / "farm.yaml", text));
  EXPECT_DOUBLE_EQ(c.wake.gauss_alpha, 0.6);
  EXPECT_DOUBLE_EQ(c.wake.gauss_beta, 0.08);
  EXPECT_DOUBLE_EQ(c.wake.gauss_ka, 0.3);
  EXPECT_DOUBLE_EQ(c.wake.gauss_kb, 0.005);
  EXPECT_DOUBLE_EQ(c.wake.ch_initial, 0.0325);
  EXPECT_DOUBLE_EQ(c.wake.ch_constant, 0.73);
  EXPECT_DOUBLE_EQ(c.wake.ch_ai, 0.8325);
  EXPECT_DOUBLE_EQ(c.wake.ch_downstream, -0.3);
  EXPECT_DOUBLE_EQ(c.wake.jensen_we, WakeSettings{}.jensen_we);
  EXPECT_DOUBLE_EQ(c.ambient.shear_exponent, 0.0);
  EXPECT_DOUBLE_EQ(c.ambient.reference_height_m, -1.0);
  EXPECT_DOUBLE_EQ(c.ambient.air_density_kg_m3, 1.225);
}

// ---------------------------------------------------------------------------------------------
// FLORIS input files

TEST(FarmConfigFloris, NamesResolveInFlorisTurbinesThenOurTurbines) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  write(dir / "farms" / "floris_turbines" / "mine.yaml", floris_turbine("mine", 100.0, 80.0));
  // ../turbines next to the farm folder is our turbine library.
  fs::create_directory_symlink(our_turbines(), dir / "turbines");
  std::string text =
      edit(floris_farm(), "turbine_type: [dtu10mw]", "turbine_type: [mine, nrel5mw, mine]");
  text = edit(text, "  turbine_library_path: " + floris_turbines().string() + "\n", "");
  text = edit(text, "reference_wind_height: -1", "reference_wind_height: 90.0");
  const FarmConfig c = load_farm_config(write(dir / "farms" / "f.yaml", text));
  ASSERT_EQ(c.turbines.size(), 3u);
  EXPECT_EQ(c.turbines[0].type->name, "mine");
  EXPECT_TRUE(c.turbines[0].type->table);
  EXPECT_EQ(c.turbines[2].type, c.turbines[0].type);
  EXPECT_EQ(c.turbines[1].type->name, "nrel5mw");
  EXPECT_TRUE(c.turbines[1].type->dynamics);
  EXPECT_DOUBLE_EQ(c.ambient.reference_height_m, 90.0);
  EXPECT_DOUBLE_EQ(c.ambient.shear_exponent, 0.12);
}

TEST(FarmConfigFloris, TurbineLibraryPathComesFirst) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  // dtu10mw exists in both; the given library wins over ../turbines.
  write(dir / "lib" / "dtu10mw.yaml", floris_turbine("my_dtu", 178.4, 119.0));
  fs::create_directory_symlink(our_turbines(), dir / "turbines");
  const std::string text =
      edit(floris_farm(), "turbine_library_path: " + floris_turbines().string(),
           "turbine_library_path: ../lib");
  const FarmConfig c = load_farm_config(write(dir / "farms" / "f.yaml", text));
  EXPECT_EQ(c.turbines[0].type->name, "my_dtu");
  EXPECT_EQ(c.turbines[0].type->file, fs::weakly_canonical(dir / "lib" / "dtu10mw.yaml"));
}

TEST(FarmConfigFloris, InlineTurbineDefinition) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  std::string inline_turbine =
      "\n    - turbine_type: inline_5MW\n"
      "      rotor_diameter: 126.0\n"
      "      hub_height: 90.0\n"
      "      power_thrust_table:\n"
      "        wind_speed: [3.0, 11.4, 25.0]\n"
      "        power: [40.0, 5000.0, 5000.0]\n"
      "        thrust_coefficient: [0.8, 0.75, 0.05]\n";
  const std::string text = edit(floris_farm(), " [dtu10mw]\n", inline_turbine);
  const FarmConfig c = load_farm_config(write(dir / "f.yaml", text));
  ASSERT_EQ(c.turbines.size(), 3u);
  EXPECT_EQ(c.turbines[0].type->name, "inline_5MW");
  EXPECT_EQ(c.turbines[2].type, c.turbines[0].type);
  EXPECT_DOUBLE_EQ(c.turbines[0].type->rotor_diameter_m, 126.0);
  EXPECT_DOUBLE_EQ(c.turbines[0].type->table->power_w[1], 5.0e6);
}

// What FLORIS's own gch.yaml carries: GCH flags on, parameter blocks for inactive models,
// deflection parameters, multidim conditions, logging. All accepted; the active constants read.
TEST(FarmConfigFloris, AcceptsGchFlagsAndInactiveBlocks) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  std::string text = edit(floris_farm(), "name: test_floris\n",
                          "name: gch_like\ndescription: x\nfloris_version: v4.0.0\n"
                          "logging: {console: {enable: true, level: WARNING}}\n");
  text =
      edit(text,
           "  enable_secondary_steering: false\n  enable_yaw_added_recovery: false\n"
           "  enable_transverse_velocities: false\n",
           "  enable_secondary_steering: true\n  enable_yaw_added_recovery: true\n"
           "  enable_transverse_velocities: true\n"
           "  enable_active_wake_mixing: false\n"
           "  wake_deflection_parameters:\n"
           "    gauss: {ad: 0.0, alpha: 0.58, bd: 0.0, beta: 0.077, dm: 1.0, ka: 0.38, kb: 0.004}\n"
           "    jimenez: {ad: 0.0, bd: 0.0, kd: 0.05}\n"
           "  wake_velocity_parameters:\n"
           "    cc: {a_s: 0.179367259, b_s: 0.0118889215}\n"
           "    gauss: {alpha: 0.6, beta: 0.08, ka: 0.35, kb: 0.005}\n"
           "    jensen: {we: 0.06}\n"
           "  wake_turbulence_parameters:\n"
           "    crespo_hernandez: {initial: 0.2, constant: 0.6, ai: 0.7, downstream: -0.3}\n");
  text = edit(text, "  air_density: 1.225\n",
              "  air_density: 1.225\n  multidim_conditions: {Tp: 2.5, Hs: 3.01}\n");
  text = edit(text, "turbine_grid_points: 3", "turbine_grid_points: 5");
  const FarmConfig c = load_farm_config(write(dir / "gch.yaml", text));
  EXPECT_EQ(c.name, "gch_like");
  EXPECT_DOUBLE_EQ(c.wake.gauss_alpha, 0.6);
  EXPECT_DOUBLE_EQ(c.wake.gauss_beta, 0.08);
  EXPECT_DOUBLE_EQ(c.wake.gauss_ka, 0.35);
  EXPECT_DOUBLE_EQ(c.wake.gauss_kb, 0.005);
  EXPECT_DOUBLE_EQ(c.wake.jensen_we, 0.06);
  EXPECT_DOUBLE_EQ(c.wake.ch_initial, 0.2);
  EXPECT_DOUBLE_EQ(c.wake.ch_constant, 0.6);
  EXPECT_DOUBLE_EQ(c.wake.ch_ai, 0.7);
  EXPECT_DOUBLE_EQ(c.wake.ch_downstream, -0.3);
  EXPECT_EQ(c.wake.rotor_points, 5);
}

TEST(FarmConfigFloris, JensenAndDefaultName) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  std::string text = edit(floris_farm(), "name: test_floris\n", "");
  text = edit(text, "velocity_model: gauss", "velocity_model: jensen");
  text = edit(text, "deflection_model: gauss", "deflection_model: jimenez");
  const FarmConfig c = load_farm_config(write(dir / "jensen_row.yaml", text));
  EXPECT_EQ(c.name, "jensen_row");
  EXPECT_EQ(c.wake.velocity_model, "jensen");
}

// ---------------------------------------------------------------------------------------------
// Errors

TEST(FarmConfigErrors, OverlappingTurbinesNameBothIndices) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  const fs::path f = write(dir / "overlap.yaml",
                           edit(project_farm(), "x_m: 2497.6, y_m: 0.0", "x_m: 100.0, y_m: 50.0"));
  expect_config_error(f, {"turbines[2]", "turbines[0]", "at least one rotor diameter"});
  // One D apart is allowed.
  const fs::path ok = write(dir / "touching.yaml",
                            edit(project_farm(), "x_m: 2497.6, y_m: 0.0", "x_m: 0.0, y_m: 178.4"));
  EXPECT_EQ(load_farm_config(ok).turbines.size(), 3u);
}

TEST(FarmConfigErrors, OverlapUsesTheMeanDiameterOfMixedTypes) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  // (178.4 + 126) / 2 = 152.2 m; the reference height is explicit as the hub heights differ.
  const std::string base =
      edit(edit(project_farm(), "{type: dtu10mw, x_m: 1248.8, y_m: 0.0}",
                "{type: nrel5mw, x_m: 0.0, y_m: Y}"),
           "turbulence_intensity: 0.06}", "turbulence_intensity: 0.06, reference_height_m: 100}");
  EXPECT_NO_THROW(load_farm_config(write(dir / "ok.yaml", edit(base, "y_m: Y", "y_m: 153.0"))));
  expect_config_error(write(dir / "bad.yaml", edit(base, "y_m: Y", "y_m: 150.0")),
                      {"turbines[1]", "turbines[0]", "152.2 m"});
}

TEST(FarmConfigErrors, FlorisOverlapNamesLayoutIndices) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  const fs::path f =
      write(dir / "f.yaml", edit(floris_farm(), "[0.0, 1248.8, 2497.6]", "[0.0, 1248.8, 1300.0]"));
  expect_config_error(f, {"farm.layout_x[2]", "farm.layout_x[1]", "turbine 3", "turbine 2"});
}

TEST(FarmConfigErrors, UnknownTurbineTypeNamesTypeAndWhereLooked) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  const fs::path f = write(dir / "t.yaml", edit(project_farm(), "{type: dtu10mw, x_m: 1248.8",
                                                "{type: dtu11mw, x_m: 1248.8"));
  expect_config_error(f, {"turbines[1].type", "unknown turbine type 'dtu11mw'", "dtu11mw.yaml",
                          our_turbines().string()});
  const fs::path g = write(dir / "g.yaml", project_grid("{type: nope, rows: 1, columns: 1, "
                                                        "spacing_x_d: 5, spacing_y_d: 5}"));
  expect_config_error(g, {"grid.type", "unknown turbine type 'nope'"});
  const fs::path p = write(dir / "p.yaml", edit(project_farm(), "{type: dtu10mw, x_m: 1248.8",
                                                "{type: missing/x.yaml, x_m: 1248.8"));
  expect_config_error(
      p, {"turbines[1].type", (dir / "missing" / "x.yaml").string(), "does not exist"});
}

TEST(FarmConfigErrors, ANameTooLongForTheSystemIsUnknownNotACrash) {
  // A 300-byte type name makes NAME.yaml longer than NAME_MAX: looking it up fails with
  // ENAMETOOLONG, which the throwing std::filesystem calls turned into a filesystem_error that
  // escaped the loader (found by fuzz_floris).
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  const std::string long_name(300, 'V');
  const fs::path f = write(dir / "f.yaml", edit(floris_farm(), "turbine_type: [dtu10mw]",
                                                "turbine_type: [" + long_name + "]"));
  expect_config_error(f, {"farm.turbine_type[0]", "unknown turbine type '" + long_name + "'"});
  const fs::path p = write(dir / "p.yaml", edit(project_farm(), "{type: dtu10mw, x_m: 1248.8",
                                                "{type: x/" + long_name + ".yaml, x_m: 1248.8"));
  expect_config_error(p, {"turbines[1].type", "does not exist"});
  const fs::path l = write(
      dir / "l.yaml", edit(floris_farm(), "turbine_library_path: " + floris_turbines().string(),
                           "turbine_library_path: " + long_name));
  expect_config_error(l, {"farm.turbine_library_path", "expected an existing folder"});
}

TEST(FarmConfigErrors, UnknownFlorisTurbineListsBothFolders) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  std::string text = edit(floris_farm(), "turbine_type: [dtu10mw]", "turbine_type: [iea_22MW]");
  text = edit(text, "  turbine_library_path: " + floris_turbines().string() + "\n", "");
  const fs::path f = write(dir / "farms" / "f.yaml", text);
  expect_config_error(f,
                      {"farm.turbine_type[0]", "unknown turbine type 'iea_22MW'",
                       (dir / "farms" / "floris_turbines").string(), (dir / "turbines").string()});
}

TEST(FarmConfigErrors, TypeFileOfNeitherFormat) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  write(dir / "odd.yaml", "name: not a turbine\n");
  const fs::path f =
      write(dir / "f.yaml", edit(project_farm(), "{type: dtu10mw, x_m: 0.0",
                                 "{type: " + (dir / "odd.yaml").string() + ", x_m: 0.0"));
  expect_config_error(f, {"turbines[0].type", "rotor:", "power_thrust_table:", "has neither"});
}

TEST(FarmConfigErrors, DirectionOutside0To360) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  for (const char* bad : {"360.0", "-5.0", "400"}) {
    const fs::path f = write(dir / "d.yaml", edit(project_farm(), "direction_deg: 270.0",
                                                  std::string("direction_deg: ") + bad));
    expect_config_error(f, {"ambient.direction_deg", ">= 0 and < 360"});
  }
  const fs::path g = write(
      dir / "fd.yaml", edit(floris_farm(), "wind_directions: [270.0]", "wind_directions: [360.0]"));
  expect_config_error(g, {"flow_field.wind_directions[0]", ">= 0 and < 360"});
  const fs::path ok =
      write(dir / "ok.yaml", edit(project_farm(), "direction_deg: 270.0", "direction_deg: 359.9"));
  EXPECT_DOUBLE_EQ(load_farm_config(ok).ambient.direction_deg, 359.9);
}

TEST(FarmConfigErrors, TurbulenceIntensityOutside0To0p5) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  for (const char* bad : {"0.51", "-0.01"}) {
    const fs::path f = write(dir / "ti.yaml", edit(project_farm(), "turbulence_intensity: 0.06",
                                                   std::string("turbulence_intensity: ") + bad));
    expect_config_error(f, {"ambient.turbulence_intensity", ">= 0 and <= 0.5"});
  }
  const fs::path g = write(dir / "fti.yaml", edit(floris_farm(), "turbulence_intensities: [0.06]",
                                                  "turbulence_intensities: [0.6]"));
  expect_config_error(g, {"flow_field.turbulence_intensities[0]", ">= 0 and <= 0.5"});
}

TEST(FarmConfigErrors, EmptyLayout) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  const fs::path f =
      write(dir / "e.yaml", "name: empty\nturbine_library: " + our_turbines().string() +
                                "\nturbines: []\n"
                                "ambient: {wind_speed_m_s: 9, direction_deg: 270, "
                                "turbulence_intensity: 0.06}\nwake: {velocity_model: gauss}\n");
  expect_config_error(f, {"turbines", "at least one turbine"});
  std::string text = edit(floris_farm(), "[0.0, 1248.8, 2497.6]", "[]");
  text = edit(text, "[0.0, 0.0, 0.0]", "[]");
  expect_config_error(write(dir / "fe.yaml", text), {"farm.layout_x", "at least one turbine"});
}

TEST(FarmConfigErrors, LayoutLengthMismatch) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  const fs::path f = write(dir / "m.yaml", edit(floris_farm(), "[0.0, 0.0, 0.0]", "[0.0, 0.0]"));
  expect_config_error(f, {"farm.layout_y", "as many positions as farm.layout_x (3), got 2"});
  const fs::path g = write(dir / "tt.yaml", edit(floris_farm(), "[dtu10mw]", "[dtu10mw, dtu10mw]"));
  expect_config_error(g, {"farm.turbine_type", "list of 1 turbine type", "or of 3"});
}

TEST(FarmConfigErrors, BothOrNeitherOfTurbinesAndGrid) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  const fs::path both = write(dir / "both.yaml", project_farm() +
                                                     "grid: {type: dtu10mw, rows: 1, columns: 1, "
                                                     "spacing_x_d: 5, spacing_y_d: 5}\n");
  expect_config_error(both, {"grid", "exactly one of turbines:", "got both"});
  const fs::path neither =
      write(dir / "neither.yaml",
            "name: n\nambient: {wind_speed_m_s: 9, direction_deg: 270, turbulence_intensity: "
            "0.06}\nwake: {velocity_model: gauss}\n");
  expect_config_error(neither, {"turbines", "exactly one of turbines:", "got neither"});
}

TEST(FarmConfigErrors, GridRowsOrColumnsBelowOne) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  const fs::path r = write(dir / "r.yaml", project_grid("{type: dtu10mw, rows: 0, columns: 3, "
                                                        "spacing_x_d: 5, spacing_y_d: 5}"));
  expect_config_error(r, {"grid.rows", "expected an integer in [1, "});
  const fs::path c = write(dir / "c.yaml", project_grid("{type: dtu10mw, rows: 3, columns: -1, "
                                                        "spacing_x_d: 5, spacing_y_d: 5}"));
  expect_config_error(c, {"grid.columns", "expected an integer in [1, "});
  const fs::path s = write(dir / "s.yaml", project_grid("{type: dtu10mw, rows: 2, columns: 2, "
                                                        "spacing_x_d: 5, spacing_y_d: 0.9}"));
  expect_config_error(s, {"grid.spacing_y_d", "at least 1 rotor diameter"});
}

TEST(FarmConfigErrors, FlorisMoreThanOneConditionPointsToSweeps) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  const fs::path f =
      write(dir / "ws.yaml", edit(floris_farm(), "wind_speeds: [9.0]", "wind_speeds: [8.0, 9.0]"));
  expect_config_error(f, {"flow_field.wind_speeds", "exactly one value, got 2",
                          "farmsim steady --direction/--wind-speed"});
  const fs::path g = write(dir / "wd.yaml", edit(floris_farm(), "wind_directions: [270.0]",
                                                 "wind_directions: [270.0, 280.0, 290.0]"));
  expect_config_error(g, {"flow_field.wind_directions", "exactly one value, got 3"});
}

TEST(FarmConfigErrors, FlorisUnsupportedModelsNameKeyAndWhatIsSupported) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  for (const char* model : {"cc", "turbopark"}) {
    const fs::path f = write(dir / "v.yaml", edit(floris_farm(), "velocity_model: gauss",
                                                  std::string("velocity_model: ") + model));
    expect_config_error(
        f, {"wake.model_strings.velocity_model", "{gauss, jensen, empirical_gauss}", model});
  }
  expect_config_error(write(dir / "c.yaml", edit(floris_farm(), "combination_model: sosfs",
                                                 "combination_model: fls")),
                      {"wake.model_strings.combination_model", "{sosfs}"});
  expect_config_error(
      write(dir / "s.yaml",
            edit(floris_farm(), "type: turbine_grid", "type: flow_field_planar_grid")),
      {"solver.type", "{turbine_grid, turbine_cubature_grid}", "flow_field_planar_grid"});
  expect_config_error(
      write(dir / "h.yaml", edit(floris_farm(), "  air_density: 1.225\n",
                                 "  air_density: 1.225\n  heterogeneous_inflow_config: {}\n")),
      {"flow_field.heterogeneous_inflow_config", "not supported", "wind_speeds"});
  expect_config_error(write(dir / "top.yaml", floris_farm() + "turbine_library: x\n"),
                      {"turbine_library", "not supported", "flow_field"});
  expect_config_error(
      write(dir / "awc.yaml", edit(floris_farm(), "  enable_transverse_velocities: false\n",
                                   "  enable_transverse_velocities: false\n"
                                   "  enable_active_wake_mixing: true\n")),
      {"wake.enable_active_wake_mixing", "expected false"});
  expect_config_error(
      write(dir / "veer.yaml", edit(floris_farm(), "wind_veer: 0.0", "wind_veer: 3.0")),
      {"flow_field.wind_veer", "expected 0"});
}

TEST(FarmConfigErrors, FlorisTurbineFileRejectsWhatIsNotModelled) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  const std::string farm =
      edit(floris_farm(), "turbine_library_path: " + floris_turbines().string(),
           "turbine_library_path: " + (dir / "lib").string());
  const fs::path f = write(dir / "f.yaml", farm);
  const fs::path t = dir / "lib" / "dtu10mw.yaml";
  const std::string good = floris_turbine("dtu10mw", 178.4, 119.0);
  const struct {
    std::string from, to;
    std::vector<std::string> parts;
  } cases[] = {
      {"TSR: 8.0\n",
       "TSR: 8.0\nmulti_dimensional_cp_ct: true\n",
       {"multi_dimensional_cp_ct", "expected false"}},
      {"TSR: 8.0\n",
       "TSR: 8.0\nfloating_tilt_table: {}\n",
       {"floating_tilt_table", "not supported", "power_thrust_table"}},
      {"operation_model: cosine-loss",
       "operation_model: simple-derating",
       {"operation_model", "{cosine-loss, simple}", "simple-derating"}},
      {"  thrust_coefficient: [0.9, 0.8, 0.1]",
       "  thrust: [0.9, 0.8, 0.1]",
       {"power_thrust_table.thrust", "FLORIS v3"}},
      {"  thrust_coefficient: [0.9, 0.8, 0.1]",
       "  thrust_coefficient: [0.9, 0.8]",
       {"power_thrust_table.thrust_coefficient", "as many values as wind_speed (3), got 2"}},
      {"[3.0, 10.0, 25.0]",
       "[3.0, 10.0, 10.0]",
       {"power_thrust_table.wind_speed[2]", "strictly increasing"}},
      {"hub_height: 119", "hub_height: 80", {"hub_height", "above the rotor radius"}},
  };
  for (const auto& c : cases) {
    write(t, edit(good, c.from, c.to));
    expect_config_error(f, c.parts, t);
  }
}

TEST(FarmConfigErrors, AirDensityMustMatchTheTablesReference) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  const fs::path f =
      write(dir / "rho.yaml", edit(floris_farm(), "air_density: 1.225", "air_density: 1.1"));
  expect_config_error(f, {"flow_field.air_density", "expected 1.225 kg/m^3", "'dtu10mw'",
                          "power_thrust_table.ref_air_density", "got 1.1"});
  // A dynamics-only type carries no table, so any density in range is fine.
  const fs::path ok =
      write(dir / "ours.yaml", edit(project_farm(), "turbulence_intensity: 0.06}",
                                    "turbulence_intensity: 0.06, air_density_kg_m3: 1.1}"));
  EXPECT_DOUBLE_EQ(load_farm_config(ok).ambient.air_density_kg_m3, 1.1);
}

TEST(FarmConfigErrors, ReferenceHeightMinusOneNeedsOneHubHeight) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  const std::string mixed =
      edit(project_farm(), "{type: dtu10mw, x_m: 1248.8", "{type: nrel5mw, x_m: 1248.8");
  expect_config_error(write(dir / "m.yaml", mixed),
                      {"ambient.reference_height_m", "hub heights 90, 119 m"});
  const std::string explicit_height = edit(mixed, "turbulence_intensity: 0.06}",
                                           "turbulence_intensity: 0.06, reference_height_m: 100}");
  EXPECT_DOUBLE_EQ(
      load_farm_config(write(dir / "ok.yaml", explicit_height)).ambient.reference_height_m, 100.0);
  const std::string zero = edit(project_farm(), "turbulence_intensity: 0.06}",
                                "turbulence_intensity: 0.06, reference_height_m: 0}");
  expect_config_error(write(dir / "z.yaml", zero), {"ambient.reference_height_m", "-1"});
}

TEST(FarmConfigErrors, UnknownKeysAndHalfFlorisFiles) {
  const test::ScratchDir scratch("farmcfg");
  const fs::path& dir = scratch.path();
  expect_config_error(write(dir / "typo.yaml", edit(project_farm(), "{velocity_model: gauss}",
                                                    "{velocity_model: gauss, gauss_alpah: 0.6}")),
                      {"wake.gauss_alpah", "unknown key"});
  expect_config_error(
      write(dir / "tk.yaml", edit(project_farm(), "{type: dtu10mw, x_m: 0.0, y_m: 0.0}",
                                  "{type: dtu10mw, x_m: 0.0, y_m: 0.0, yaw_deg: 5}")),
      {"turbines[0].yaw_deg", "unknown key"});
  expect_config_error(write(dir / "half.yaml", "farm: {layout_x: [0], layout_y: [0]}\n"),
                      {"flow_field", "both farm: and flow_field:"});
  expect_config_error(
      write(dir / "vm.yaml", edit(project_farm(), "velocity_model: gauss", "velocity_model: cc")),
      {"wake.velocity_model", "{gauss, jensen, empirical_gauss}"});
}

}  // namespace
}  // namespace farm::core
