// `farmsim study wake-models` (farmsim/lib/study_wake_models.h): rows along the main direction,
// the Gaussian direction average, and the CSV.
#include "farmsim/lib/study_wake_models.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "core/farm/farm_config.h"
#include "farmsim/lib/steady_farm.h"

namespace farm::sim {
namespace {

namespace fs = std::filesystem;

core::FarmConfig row5() {
  return core::load_farm_config(fs::path(FARM_SOURCE_DIR) / "configs" / "farms" / "row5_7d.yaml");
}

TEST(StudyWakeModels, RowsFollowTheMainDirectionAndStartAtOne) {
  const auto farm = row5();
  WakeModelStudyOptions o;
  o.sigma_deg = 0.0;
  const auto rows = study_wake_models(farm, default_wake_model_choices(), o);
  ASSERT_EQ(rows.size(), 15u * 5u);  // 3 models x 5 grids x 5 rows
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const RowPower& r = rows[k];
    EXPECT_EQ(r.row, static_cast<int>(k % 5) + 1);
    EXPECT_EQ(r.turbines, 1);
    if (r.row == 1) {
      EXPECT_EQ(r.power_ratio, 1.0);
      EXPECT_EQ(r.downwind_m, 0.0);
    } else {
      EXPECT_LT(r.power_ratio, 0.9) << r.model << " " << r.grid << " row " << r.row;
      EXPECT_GT(r.downwind_m, rows[k - 1].downwind_m);
    }
  }
  // Without direction uncertainty it is the steady farm at the main direction.
  core::FarmConfig f = farm;
  f.wake.velocity_model = "empirical_gauss";
  f.wake.turbulence_model = "wake_induced_mixing";
  f.wake.rotor_grid = "turbine_cubature_grid";
  f.wake.rotor_points = 4;
  const auto steady =
      evaluate_steady_farm(f, {farm.ambient.wind_speed_m_s}, {farm.ambient.direction_deg},
                           farm.ambient.turbulence_intensity, "");
  const RowPower* found = nullptr;
  for (const auto& r : rows) {
    if (r.model == "empirical_gauss" && r.grid == "turbine_cubature_grid" && r.rotor_points == 4 &&
        r.row == 5) {
      found = &r;
    }
  }
  ASSERT_NE(found, nullptr);
  EXPECT_DOUBLE_EQ(found->power_kW, steady[4].power_kW);
}

TEST(StudyWakeModels, DirectionUncertaintyRaisesTheDeepRowsOfAnAlignedRow) {
  const auto farm = row5();
  const std::vector<WakeModelChoice> one{{"empirical_gauss", "turbine_cubature_grid", 4}};
  WakeModelStudyOptions sharp;
  sharp.sigma_deg = 0.0;
  WakeModelStudyOptions spread;
  spread.sigma_deg = 5.0;
  const auto a = study_wake_models(farm, one, sharp);
  const auto b = study_wake_models(farm, one, spread);
  ASSERT_EQ(a.size(), 5u);
  ASSERT_EQ(b.size(), 5u);
  for (int r = 1; r < 5; ++r) EXPECT_GT(b[r].power_ratio, a[r].power_ratio) << "row " << r + 1;
}

TEST(StudyWakeModels, WritesTheCsv) {
  const fs::path dir =
      fs::temp_directory_path() / ("plant_tests_study_" + std::to_string(::getpid()));
  WakeModelStudyOptions o;
  o.sigma_deg = 2.0;
  const auto rows = study_wake_models(row5(), {{"gauss", "turbine_grid", 3}}, o);
  write_wake_model_study(rows, dir, false);
  std::ifstream in(dir / "wake_models.csv");
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header, "model,grid,rotor_points,row,downwind_m,turbines,power_kW,power_ratio");
  int lines = 0;
  while (std::getline(in, line)) ++lines;
  EXPECT_EQ(lines, 5);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace farm::sim
