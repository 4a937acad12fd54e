// The wake keys of the farm file and of a FLORIS input (core/farm/farm_config.cpp): the empirical
// Gaussian and the cubature grid are read as FLORIS defines them, and every unsupported string or
// option is a ConfigError naming the file and the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <unistd.h>

#include "core/config/config_error.h"
#include "core/farm/farm_config.h"
#include "farmsim/lib/study_wake_models.h"

namespace farm {
namespace {

namespace fs = std::filesystem;

class WakeConfig : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("plant_tests_wake_config_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The first reference case of `model` (a complete FLORIS input), as JSON.
  static nlohmann::json floris_input(const std::string& model) {
    std::ifstream in(fs::path(FARM_SOURCE_DIR) / "tests" / "data" / "floris_reference" /
                     "floris_reference_cases.json");
    const auto j = nlohmann::json::parse(in);
    for (const auto& c : j.at("cases")) {
      if (c.at("model") == model) return c.at("floris_input");
    }
    throw std::runtime_error("no case " + model);
  }

  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }

  // Loading `file` throws a ConfigError whose message holds the file and every part.
  static void expect_error(const fs::path& file, const std::vector<std::string>& parts) {
    try {
      core::load_farm_config(file);
      ADD_FAILURE() << file << " loaded; expected an error naming " << parts.front();
    } catch (const core::ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
      for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << p << " in " << msg;
    }
  }

  static std::string project_farm(const std::string& wake) {
    return "name: t\n"
           "turbine_library: " +
           (fs::path(FARM_SOURCE_DIR) / "configs" / "turbines").string() +
           "\n"
           "turbines:\n"
           "  - {type: dtu10mw, x_m: 0.0, y_m: 0.0}\n"
           "  - {type: dtu10mw, x_m: 1248.8, y_m: 0.0}\n"
           "ambient: {wind_speed_m_s: 9.0, direction_deg: 270.0, turbulence_intensity: 0.06}\n"
           "wake: " +
           wake + "\n";
  }

  fs::path dir_;
};

TEST_F(WakeConfig, FlorisEmpiricalGaussOnCubatureReadsAsTheFileSays) {
  auto j = floris_input("empirical_gauss_cubature4");
  auto& p = j["wake"]["wake_velocity_parameters"]["empirical_gauss"];
  p["wake_expansion_rates"] = {0.02, 0.01, 0.005};
  p["breakpoints_D"] = {5, 12};
  p["sigma_0_D"] = 0.3;
  j["wake"]["wake_turbulence_parameters"]["wake_induced_mixing"]["atmospheric_ti_gain"] = 0.1;
  j["wake"]["wake_deflection_parameters"]["empirical_gauss"]["deflection_rate"] = 20;
  const auto c = core::load_farm_config(write("emg.yaml", j.dump()));
  EXPECT_EQ(c.wake.velocity_model, "empirical_gauss");
  EXPECT_EQ(c.wake.turbulence_model, "wake_induced_mixing");
  EXPECT_EQ(c.wake.rotor_grid, "turbine_cubature_grid");
  EXPECT_EQ(c.wake.rotor_points, 4);
  EXPECT_EQ(c.wake.emg_wake_expansion_rates, (std::vector<double>{0.02, 0.01, 0.005}));
  EXPECT_EQ(c.wake.emg_breakpoints_d, (std::vector<double>{5, 12}));
  EXPECT_EQ(c.wake.emg_sigma_0_d, 0.3);
  EXPECT_EQ(c.wake.emg_smoothing_length_d, 2.0);
  EXPECT_EQ(c.wake.emg_mixing_gain_velocity, 2.0);
  EXPECT_EQ(c.wake.emg_deflection_rate, 20.0);
  EXPECT_EQ(c.wake.wim_atmospheric_ti_gain, 0.1);
  ASSERT_EQ(c.wake.rotor_tilt_deg.size(), c.turbines.size());
  EXPECT_EQ(c.wake.rotor_tilt_deg[0], 5.0);  // the NREL 5 MW's ref_tilt
}

TEST_F(WakeConfig, FlorisUnsupportedEmpiricalOptionsNameTheirKey) {
  const auto base = floris_input("empirical_gauss_grid3");
  struct Case {
    std::string name;
    std::function<void(nlohmann::json&)> edit;
    std::vector<std::string> parts;
  };
  const std::vector<Case> cases{
      {"turbulence",
       [](auto& j) { j["wake"]["model_strings"]["turbulence_model"] = "crespo_hernandez"; },
       {"wake.model_strings.turbulence_model", "{wake_induced_mixing}", "crespo_hernandez"}},
      {"deflection",
       [](auto& j) { j["wake"]["model_strings"]["deflection_model"] = "gauss"; },
       {"wake.model_strings.deflection_model", "{empirical_gauss}"}},
      {"steering",
       [](auto& j) { j["wake"]["enable_secondary_steering"] = true; },
       {"wake.enable_secondary_steering", "empirical_gauss"}},
      {"rates",
       [](auto& j) {
         j["wake"]["wake_velocity_parameters"]["empirical_gauss"]["breakpoints_D"] = {5, 10};
       },
       {"wake.wake_velocity_parameters.empirical_gauss.wake_expansion_rates",
        "one more wake expansion rate than breakpoints"}},
      {"awc",
       [](auto& j) {
         j["wake"]["wake_velocity_parameters"]["empirical_gauss"]["awc_mode"] = "helix";
       },
       {"wake.wake_velocity_parameters.empirical_gauss.awc_mode", "{baseline}"}},
      {"typo",
       [](auto& j) { j["wake"]["wake_velocity_parameters"]["empirical_gauss"]["sigma0_D"] = 0.3; },
       {"wake.wake_velocity_parameters.empirical_gauss.sigma0_D", "sigma_0_D"}},
      {"cubature8",
       [](auto& j) {
         j["solver"]["type"] = "turbine_cubature_grid";
         j["solver"]["turbine_grid_points"] = 8;
       },
       {"solver.turbine_grid_points", "6"}},
      {"velocity",
       [](auto& j) { j["wake"]["model_strings"]["velocity_model"] = "turbopark"; },
       {"wake.model_strings.velocity_model", "{gauss, jensen, empirical_gauss}", "turbopark"}},
  };
  for (const Case& c : cases) {
    auto j = base;
    c.edit(j);
    SCOPED_TRACE(c.name);
    expect_error(write(c.name + ".yaml", j.dump()), c.parts);
  }
}

TEST_F(WakeConfig, FlorisGaussWithMixingIsRefused) {
  auto j = floris_input("gauss_cubature2");
  j["wake"]["model_strings"]["turbulence_model"] = "wake_induced_mixing";
  expect_error(write("g.yaml", j.dump()),
               {"wake.model_strings.turbulence_model", "{crespo_hernandez}"});
}

TEST_F(WakeConfig, ProjectFarmKeysMapToTheModel) {
  const auto c = core::load_farm_config(
      write("p.yaml", project_farm("{velocity_model: empirical_gauss, rotor_grid: "
                                   "turbine_cubature_grid, rotor_points: 4, emg_sigma_0_d: 0.25, "
                                   "emg_wake_expansion_rates: [0.03], emg_breakpoints_d: [], "
                                   "wim_atmospheric_ti_gain: 0.05, rotor_tilt_deg: 6}")));
  EXPECT_EQ(c.wake.velocity_model, "empirical_gauss");
  EXPECT_EQ(c.wake.turbulence_model, "wake_induced_mixing");  // the model's own, by default
  EXPECT_EQ(c.wake.rotor_grid, "turbine_cubature_grid");
  EXPECT_EQ(c.wake.rotor_points, 4);
  EXPECT_EQ(c.wake.emg_sigma_0_d, 0.25);
  EXPECT_EQ(c.wake.emg_wake_expansion_rates, std::vector<double>{0.03});
  EXPECT_TRUE(c.wake.emg_breakpoints_d.empty());
  EXPECT_EQ(c.wake.wim_atmospheric_ti_gain, 0.05);
  EXPECT_EQ(c.wake.rotor_tilt_deg, (std::vector<double>{6.0, 6.0}));
  // The defaults keep the existing model and grid.
  const auto g = core::load_farm_config(write("g.yaml", project_farm("{velocity_model: gauss}")));
  EXPECT_EQ(g.wake.rotor_grid, "turbine_grid");
  EXPECT_EQ(g.wake.turbulence_model, "crespo_hernandez");
}

TEST_F(WakeConfig, ProjectFarmBadKeysNameTheKey) {
  expect_error(write("a.yaml", project_farm("{velocity_model: gauss, rotor_grid: cubature}")),
               {"wake.rotor_grid", "{turbine_grid, turbine_cubature_grid}"});
  expect_error(write("b.yaml", project_farm("{velocity_model: gauss, rotor_grid: "
                                            "turbine_cubature_grid, rotor_points: 7}")),
               {"wake.rotor_points", "6"});
  expect_error(write("c.yaml", project_farm("{velocity_model: empirical_gauss, "
                                            "turbulence_model: crespo_hernandez}")),
               {"wake.turbulence_model", "{wake_induced_mixing}"});
  expect_error(
      write("d.yaml", project_farm("{velocity_model: empirical_gauss, emg_breakpoints_d: [5, 9]}")),
      {"wake.emg_wake_expansion_rates", "one more wake expansion rate"});
  expect_error(write("e.yaml", project_farm("{velocity_model: empirical_gauss, emg_sigma_0: 1}")),
               {"wake.emg_sigma_0", "unknown key"});
}

TEST_F(WakeConfig, StudyCommandRejectsBadOptionsWithConfigError) {
  const fs::path farm = write("p.yaml", project_farm("{velocity_model: gauss}"));
  sim::WakeModelStudyOptions o;
  o.sigma_deg = -1;
  EXPECT_THROW(sim::wake_models_command(farm, dir_ / "out", o, false), core::ConfigError);
  o = {};
  o.direction_step_deg = 0;
  EXPECT_THROW(sim::wake_models_command(farm, dir_ / "out", o, false), core::ConfigError);
}

}  // namespace
}  // namespace farm
