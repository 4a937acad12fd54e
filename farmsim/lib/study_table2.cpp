#include "farmsim/lib/study_table2.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "farmsim/lib/results.h"
#include "farmsim/lib/simulation.h"

namespace farm::sim {

const std::vector<PaperTable2Row>& paper_table2() {
  static const std::vector<PaperTable2Row> rows = {{500, 2.35, 0.0750, 2.1},
                                                   {475, 7.23, 0.2175, 6.2},
                                                   {450, 12.12, 0.3826, 10.9},
                                                   {425, 16.99, 0.5382, 15.4}};
  return rows;
}

namespace {
double max_of(const std::vector<double>& v) {
  double m = -std::numeric_limits<double>::infinity();
  for (double x : v) m = std::max(m, x);
  return m;
}
}  // namespace

std::vector<Table2Row> run_table2(const Scenario& base, const std::vector<double>& limits_n,
                                  const std::filesystem::path& out_dir, bool plots) {
  namespace fs = std::filesystem;
  fs::create_directories(out_dir / "runs");
  const double p_base_w = base.power_reference_w->at(0.0);

  Scenario unconstrained = base;
  unconstrained.thrust_limit_n = nullptr;
  const RunResult ref = run_scenario(unconstrained, SeriesOutput::in_memory());
  write_results(out_dir / "runs" / "unconstrained", unconstrained, ref, {plots, "inproc"});
  const auto& p_ref_kw = ref.series.column("GenPwr_kW");
  const double f_max_ref = max_of(ref.series.column("RotThrust_kN"));

  std::vector<Table2Row> rows;
  rows.push_back({std::numeric_limits<double>::quiet_NaN(), f_max_ref, 0.0, 0.0, 0.0, 0.0,
                  ref.summary["turbines"][0]["mode_switches"].get<long>(), 0.0});
  for (double limit : limits_n) {
    Scenario s = base;
    s.thrust_limit_n = core::make_constant(limit);
    const RunResult r = run_scenario(s, SeriesOutput::in_memory());
    char name[64];
    std::snprintf(name, sizeof name, "limit_%.0fkN", limit / 1e3);
    write_results(out_dir / "runs" / name, s, r, {plots, "inproc"});
    const auto& p_kw = r.series.column("GenPwr_kW");
    double loss_kw = 0;
    for (std::size_t i = 0; i < p_kw.size(); ++i)
      loss_kw = std::max(loss_kw, p_ref_kw[i] - p_kw[i]);
    Table2Row row;
    row.thrust_ref_kN = limit / 1e3;
    row.max_thrust_kN = max_of(r.series.column("RotThrust_kN"));
    row.thrust_reduction_pct = 100.0 * (f_max_ref - row.max_thrust_kN) / f_max_ref;
    row.paper_thrust_reduction_pct = 100.0 * (f_max_ref - row.thrust_ref_kN) / f_max_ref;
    row.max_power_loss_MW = loss_kw / 1e3;
    row.power_reduction_pct = 100.0 * loss_kw * 1e3 / p_base_w;
    row.mode_switches = r.summary["turbines"][0]["mode_switches"].get<long>();
    row.time_above_limit_s = r.summary["turbines"][0]["time_above_limit_s"].get<double>();
    rows.push_back(row);
  }

  const fs::path csv = out_dir / "table2.csv";
  std::FILE* f = std::fopen(csv.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + csv.string());
  std::fprintf(f,
               "thrust_ref_kN,max_thrust_kN,thrust_reduction_pct,paper_thrust_reduction_pct,"
               "max_power_loss_MW,power_reduction_pct\n");
  for (const auto& r : rows) {
    if (std::isnan(r.thrust_ref_kN)) {
      std::fprintf(f, "none,%.3f,%.3f,0,%.4f,%.3f\n", r.max_thrust_kN, r.thrust_reduction_pct,
                   r.max_power_loss_MW, r.power_reduction_pct);
    } else {
      std::fprintf(f, "%.0f,%.3f,%.3f,%.3f,%.4f,%.3f\n", r.thrust_ref_kN, r.max_thrust_kN,
                   r.thrust_reduction_pct, r.paper_thrust_reduction_pct, r.max_power_loss_MW,
                   r.power_reduction_pct);
    }
  }
  std::fclose(f);
  if (plots) {
    const fs::path script = plot_script_path().parent_path() / "plot_table2.py";
    if (!run_python_script(script, {out_dir.string()}))
      std::fprintf(stderr, "warning: /usr/bin/python3 %s %s failed\n", script.c_str(),
                   out_dir.c_str());
  }
  return rows;
}

}  // namespace farm::sim
