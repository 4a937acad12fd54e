#include "farmsim/lib/study_wake_models.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "core/config/config_error.h"
#include "farmsim/lib/results.h"
#include "farmsim/lib/steady_farm.h"

namespace farm::sim {

namespace fs = std::filesystem;

std::string WakeModelChoice::label() const {
  return velocity_model + (rotor_grid == "turbine_cubature_grid" ? " cubature " : " grid ") +
         std::to_string(rotor_points);
}

std::vector<WakeModelChoice> default_wake_model_choices() {
  std::vector<WakeModelChoice> out;
  for (const char* model : {"gauss", "jensen", "empirical_gauss"}) {
    for (int n : {3, 5}) out.push_back({model, "turbine_grid", n});
    for (int n : {2, 4, 6}) out.push_back({model, "turbine_cubature_grid", n});
  }
  return out;
}

std::vector<RowPower> study_wake_models(const core::FarmConfig& farm,
                                        const std::vector<WakeModelChoice>& choices,
                                        const WakeModelStudyOptions& o) {
  const double theta0 = o.direction_deg < 0 ? farm.ambient.direction_deg : o.direction_deg;
  const double u = o.wind_speed_m_s < 0 ? farm.ambient.wind_speed_m_s : o.wind_speed_m_s;
  const double ti =
      o.turbulence_intensity < 0 ? farm.ambient.turbulence_intensity : o.turbulence_intensity;
  if (!(o.sigma_deg >= 0) || !(o.direction_step_deg > 0)) {
    throw std::invalid_argument("wake-models: sigma >= 0 and a direction step > 0 expected");
  }
  // Directions and their Gaussian weights.
  std::vector<double> dirs, weights;
  const int half =
      o.sigma_deg > 0 ? static_cast<int>(std::floor(3.0 * o.sigma_deg / o.direction_step_deg)) : 0;
  double wsum = 0;
  for (int k = -half; k <= half; ++k) {
    const double off = k * o.direction_step_deg;
    double d = std::fmod(theta0 + off, 360.0);
    if (d < 0) d += 360.0;
    const double w = o.sigma_deg > 0 ? std::exp(-off * off / (2 * o.sigma_deg * o.sigma_deg)) : 1.0;
    dirs.push_back(d);
    weights.push_back(w);
    wsum += w;
  }
  for (double& w : weights) w /= wsum;

  // Rows along theta0: downwind coordinate, grouped within half a rotor diameter.
  const double th = theta0 * std::numbers::pi / 180.0;
  const std::size_t n = farm.turbines.size();
  std::vector<double> xd(n);
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) {
    xd[i] = -(farm.turbines[i].x_m * std::sin(th) + farm.turbines[i].y_m * std::cos(th));
    order[i] = i;
  }
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return xd[a] < xd[b]; });
  std::vector<int> row_of(n, 0);
  std::vector<double> row_start;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k];
    const double half_d = 0.5 * farm.turbines[i].type->rotor_diameter_m;
    if (row_start.empty() || xd[i] - row_start.back() > half_d) row_start.push_back(xd[i]);
    row_of[i] = static_cast<int>(row_start.size()) - 1;
  }

  std::vector<RowPower> out;
  for (const WakeModelChoice& c : choices) {
    core::FarmConfig f = farm;
    f.wake.velocity_model = c.velocity_model;
    f.wake.turbulence_model =
        c.velocity_model == "empirical_gauss" ? "wake_induced_mixing" : "crespo_hernandez";
    f.wake.rotor_grid = c.rotor_grid;
    f.wake.rotor_points = c.rotor_points;
    const auto rows = evaluate_steady_farm(f, {u}, dirs, ti, "");
    std::vector<double> p(n, 0.0);
    for (std::size_t k = 0; k < dirs.size(); ++k) {
      for (std::size_t i = 0; i < n; ++i) p[i] += weights[k] * rows[k * n + i].power_kW;
    }
    std::vector<double> sum(row_start.size(), 0.0);
    std::vector<int> count(row_start.size(), 0);
    for (std::size_t i = 0; i < n; ++i) {
      sum[static_cast<std::size_t>(row_of[i])] += p[i];
      ++count[static_cast<std::size_t>(row_of[i])];
    }
    const double first = sum[0] / count[0];
    for (std::size_t r = 0; r < row_start.size(); ++r) {
      const double mean = sum[r] / count[r];
      out.push_back({c.velocity_model, c.rotor_grid, c.rotor_points, static_cast<int>(r) + 1,
                     row_start[r] - row_start[0], count[r], mean, first > 0 ? mean / first : 0.0});
    }
  }
  return out;
}

void write_wake_model_study(const std::vector<RowPower>& rows, const fs::path& out_dir, bool plot) {
  fs::create_directories(out_dir);
  const fs::path csv = out_dir / "wake_models.csv";
  std::FILE* f = std::fopen(csv.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + csv.string());
  std::fprintf(f, "model,grid,rotor_points,row,downwind_m,turbines,power_kW,power_ratio\n");
  for (const auto& r : rows) {
    std::fprintf(f, "%s,%s,%d,%d,%.3f,%d,%.3f,%.6f\n", r.model.c_str(), r.grid.c_str(),
                 r.rotor_points, r.row, r.downwind_m, r.turbines, r.power_kW, r.power_ratio);
  }
  std::fclose(f);
  if (plot) {
    const fs::path script = plot_script_path().parent_path() / "plot_wake_models.py";
    if (!run_python_script(script, {out_dir.string()})) {
      std::fprintf(stderr, "warning: /usr/bin/python3 %s %s failed\n", script.c_str(),
                   out_dir.c_str());
    }
  }
}

int wake_models_command(const fs::path& farm_file, const fs::path& out_dir,
                        const WakeModelStudyOptions& options, bool plot) {
  const core::FarmConfig farm = core::load_farm_config(farm_file);
  if (!(options.sigma_deg >= 0.0 && options.sigma_deg <= 45.0)) {
    throw core::ConfigError("command line", "--sigma",
                            "expected a standard deviation in [0, 45] deg");
  }
  if (!(options.direction_step_deg > 0.0 && options.direction_step_deg <= 10.0)) {
    throw core::ConfigError("command line", "--direction-step", "expected a step in (0, 10] deg");
  }
  if (options.direction_deg >= 360.0) {
    throw core::ConfigError("command line", "--direction", "expected a direction in [0, 360) deg");
  }
  if (options.turbulence_intensity > 0.5) {
    throw core::ConfigError("command line", "--ti", "expected a TI in [0, 0.5]");
  }
  const auto rows = study_wake_models(farm, default_wake_model_choices(), options);
  write_wake_model_study(rows, out_dir, plot);
  std::printf("%-34s %6s %10s %10s\n", "model and grid", "rows", "last kW", "last/first");
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (k + 1 < rows.size() && rows[k + 1].row != 1) continue;  // the last row of each choice
    const auto& r = rows[k];
    const WakeModelChoice c{r.model, r.grid, r.rotor_points};
    std::printf("%-34s %6d %10.1f %10.4f\n", c.label().c_str(), r.row, r.power_kW, r.power_ratio);
  }
  std::printf("results: %s\n", fs::absolute(out_dir / "wake_models.csv").string().c_str());
  return 0;
}

}  // namespace farm::sim
