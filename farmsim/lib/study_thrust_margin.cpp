#include "farmsim/lib/study_thrust_margin.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "farmsim/lib/results.h"
#include "farmsim/lib/simulation.h"

namespace farm::sim {

namespace {
ThrustMarginRow measure(const Scenario& s, double margin) {
  Scenario run = s;
  run.controller.thrust.thrust_margin = margin;
  const RunResult r = run_scenario(run, SeriesOutput::in_memory());
  const auto& t = r.series.column("Time_s");
  const auto& f = r.series.column("RotThrust_kN");
  const auto& lim = r.series.column("ThrustLim_kN");
  const double dt = t.size() > 1 ? t[1] - t[0] : 0.0;
  ThrustMarginRow row;
  row.margin = margin;
  long above2 = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    row.peak_ratio = std::max(row.peak_ratio, f[i] / lim[i]);
    if (f[i] > lim[i]) row.time_above_limit_s += dt;
    if (f[i] > 1.02 * lim[i]) row.time_above_2pct_s += dt, ++above2;
  }
  row.fraction_above_2pct = t.empty() ? 0.0 : static_cast<double>(above2) / t.size();
  const auto& turbine = r.summary["turbines"][0];
  row.tower_del_kNm = turbine["tower_base_DEL_kNm"].get<double>();
  row.energy_MWh = turbine["energy_MWh"].get<double>();
  return row;
}
}  // namespace

std::vector<ThrustMarginRow> run_thrust_margin_study(const Scenario& s, std::vector<double> margins,
                                                     const std::filesystem::path& out_dir,
                                                     bool plots) {
  if (!s.thrust_limit_n) {
    throw std::invalid_argument(s.file.string() +
                                ": references.thrust_limit_n: the thrust-margin study needs a "
                                "thrust limit");
  }
  for (double m : margins) {
    if (!(m >= 0 && m < 0.5)) {
      throw std::invalid_argument("--margins: expected values in [0, 0.5), got " +
                                  std::to_string(m));
    }
  }
  std::sort(margins.begin(), margins.end());
  margins.erase(std::unique(margins.begin(), margins.end()), margins.end());
  if (margins.empty() || margins.front() != 0.0) margins.insert(margins.begin(), 0.0);
  std::vector<ThrustMarginRow> rows;
  for (double m : margins) rows.push_back(measure(s, m));
  for (auto& r : rows) r.energy_lost_MWh = rows.front().energy_MWh - r.energy_MWh;

  std::filesystem::create_directories(out_dir);
  const auto csv = out_dir / "thrust_margin.csv";
  std::FILE* f = std::fopen(csv.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + csv.string());
  std::fprintf(f,
               "margin,peak_thrust_over_limit,time_above_limit_s,time_above_2pct_s,"
               "fraction_above_2pct,tower_base_DEL_kNm,energy_MWh,energy_lost_MWh\n");
  for (const auto& r : rows) {
    std::fprintf(f, "%.4f,%.5f,%.2f,%.2f,%.5f,%.1f,%.6f,%.6f\n", r.margin, r.peak_ratio,
                 r.time_above_limit_s, r.time_above_2pct_s, r.fraction_above_2pct, r.tower_del_kNm,
                 r.energy_MWh, r.energy_lost_MWh);
  }
  std::fclose(f);
  if (plots) {
    const auto script = plot_script_path().parent_path() / "plot_thrust_margin.py";
    if (!run_python_script(script, {out_dir.string()})) {
      std::fprintf(stderr, "warning: /usr/bin/python3 %s %s failed\n", script.c_str(),
                   out_dir.c_str());
    }
  }
  return rows;
}

}  // namespace farm::sim
