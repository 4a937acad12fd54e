// The 96 FLORIS 4.4.2 reference cases (tests/data/floris_reference/README.md): each complete
// FLORIS input is read as the file says (load_farm_config) and solved at steady state
// (evaluate_steady_farm); every turbine's rotor-averaged wind must be within 0.5 % of FLORIS's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include <unistd.h>

#include "core/farm/farm_config.h"
#include "farmsim/lib/steady_farm.h"

namespace farm {
namespace {

namespace fs = std::filesystem;

constexpr double kWindTolerance = 0.005;  // relative, per turbine (the bound)

const nlohmann::json& cases() {
  static const nlohmann::json j = [] {
    std::ifstream in(fs::path(FARM_SOURCE_DIR) / "tests" / "data" / "floris_reference" /
                     "floris_reference_cases.json");
    return nlohmann::json::parse(in);
  }();
  return j.at("cases");
}

struct Worst {
  double wind = 0, power = 0, ti = 0;
  int cases = 0;
};

// Runs one case through the FLORIS reader (the input is JSON, which is YAML) and the steady
// solver; returns the largest relative errors of wind, power and turbine TI.
Worst run_case(const nlohmann::json& c, const fs::path& dir, int index) {
  const fs::path file = dir / ("case_" + std::to_string(index) + ".yaml");
  {
    std::ofstream out(file);
    out << c.at("floris_input").dump(1);
  }
  const core::FarmConfig farm = core::load_farm_config(file);
  const double u = c.at("wind_speed_m_s").get<double>();
  const double wd = c.at("wind_direction_deg").get<double>();
  const double ti = c.at("turbulence_intensity").get<double>();
  const auto rows = sim::evaluate_steady_farm(farm, {u}, {wd}, ti, "");
  const auto& wind = c.at("rotor_averaged_wind_m_s");
  const auto& power = c.at("power_W");
  const auto& tis = c.at("turbine_ti");
  EXPECT_EQ(rows.size(), wind.size());
  Worst w;
  for (std::size_t i = 0; i < rows.size() && i < wind.size(); ++i) {
    const double ref = wind[i].get<double>();
    const double err = std::abs(rows[i].wind_m_s - ref) / ref;
    EXPECT_LE(err, kWindTolerance)
        << c.at("model").get<std::string>() << " " << c.at("layout").get<std::string>() << " "
        << c.at("turbine").get<std::string>() << " wd " << wd << " U " << u << " turbine " << i + 1
        << ": " << rows[i].wind_m_s << " m/s, FLORIS " << ref;
    w.wind = std::max(w.wind, err);
    const double p_ref = power[i].get<double>();
    if (p_ref > 0) w.power = std::max(w.power, std::abs(rows[i].power_kW * 1e3 - p_ref) / p_ref);
    const double ti_ref = tis[i].get<double>();
    w.ti = std::max(w.ti, std::abs(rows[i].turbulence_intensity - ti_ref) / ti_ref);
  }
  return w;
}

TEST(FlorisReference, EveryTurbineWithinHalfAPercentOfFloris) {
  const fs::path dir =
      fs::temp_directory_path() / ("plant_tests_floris_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::map<std::string, Worst> by_model;  // model and grid -> worst errors
  int index = 0;
  for (const auto& c : cases()) {
    const Worst w = run_case(c, dir, index++);
    Worst& m = by_model[c.at("model").get<std::string>()];
    m.wind = std::max(m.wind, w.wind);
    m.power = std::max(m.power, w.power);
    m.ti = std::max(m.ti, w.ti);
    ++m.cases;
  }
  fs::remove_all(dir);
  EXPECT_EQ(index, 96);
  EXPECT_EQ(by_model.size(), 4u);
  for (const auto& [model, w] : by_model) {
    std::printf("%-28s %2d cases: max |error| wind %.2e %%, power %.2e %%, turbine TI %.2e %%\n",
                model.c_str(), w.cases, 100 * w.wind, 100 * w.power, 100 * w.ti);
    // Power (from the power-effective wind) and the turbines' TI follow FLORIS as closely.
    EXPECT_LE(w.power, kWindTolerance) << model;
    EXPECT_LE(w.ti, kWindTolerance) << model;
  }
}

}  // namespace
}  // namespace farm
