#include "recorder/node/recorder.h"

#include <Eigen/Dense>

#include <algorithm>
#include <numbers>

#include "farm_controller/dispatch/farm_metrics.h"
#include "plant/wake/wake_model.h"
#include "recorder/results/turbine_channels.h"
#include "scenario/farm_references.h"

namespace farm::sim {

namespace {
constexpr double kRadSToRpm = 30.0 / std::numbers::pi;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// Farm tracking metrics start after the start-up transient (the first dispatch moves every
// turbine from greedy to its share).
constexpr double kMetricsFromS = 60.0;
}  // namespace

Recorder::Recorder(const FarmScenario& s, const SeriesOutput& output)
    : s_(s),
      n_(s.farm.turbines.size()),
      result_{TimeSeries({"Time_s", "FarmPwr_kW", "FarmPwrRef_kW", "FarmPwrAvail_kW",
                          "FarmDemand_kW", "AmbWind_m_s", "WindDir_deg"},
                         output.storage(kFarmCsvName)),
              {},
              {},
              {}},
      metrics_(n_, TurbineMetrics(s.control_step_s)),
      with_limit_(n_),
      final_ct_(n_, 0.0) {
  if (s.farm_controller)
    farm_metrics_.emplace(s.control_step_s, farmctl::FarmMetricsOptions{kMetricsFromS, {}});
  for (std::size_t i = 0; i < n_; ++i) {
    with_limit_[i] = static_cast<bool>(s.references[i].thrust_limit_n);
    result_.turbines.emplace_back(turbine_channel_names(with_limit_[i]),
                                  output.storage(turbine_csv_name(s.farm.turbines[i].id)));
  }
}

bool Recorder::expects_farm_status(long k) const {
  return s_.farm_controller && k % s_.farm_controller->period_steps == 0;
}

void Recorder::add(long k, const std::vector<transport::TurbineMeasurement>& m,
                   const std::vector<transport::PlantTruth>& truth,
                   const std::vector<transport::TurbineCommand>& cmd,
                   const std::vector<transport::TurbineStatus>& st,
                   const transport::FarmStatus* farm_status) {
  const double dt = s_.control_step_s;
  const double t = static_cast<double>(k) * dt;
  double p_farm = 0, p_ref = 0, p_av = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    metrics_[i].add(m[i].electrical_power_w, truth[i].thrust_n, st[i].thrust_estimate_n,
                    truth[i].tower_base_moment_n_m, m[i].pitch_rad, truth[i].wind_m_s,
                    st[i].wind_estimate_m_s, st[i].thrust_limit_n);
    p_farm += m[i].electrical_power_w;
    p_ref += st[i].power_reference_w;
    p_av += st[i].available_power_w;
    final_ct_[i] = truth[i].thrust_coefficient;
  }
  if (farm_status) {
    demand_w_ = farm_status->demand_w;
    redistributed_w_ = farm_status->redistributed_w;
    available_at_start_w_ = farm_status->available_at_start_w;
  }
  if (farm_metrics_) farm_metrics_->add(demand_w_, p_farm, redistributed_w_);
  if (k > 0) farm_energy_j_ += 0.5 * (p_farm + last_farm_power_w_) * dt;
  farm_power_sum_w_ += p_farm;
  last_farm_power_w_ = p_farm;
  if (k % s_.output_every == 0) {
    const auto a = ambient_at(s_, t);
    result_.farm.append({t, p_farm * 1e-3, p_ref * 1e-3, p_av * 1e-3, demand_w_ * 1e-3,
                         a.wind_speed_m_s, a.direction_deg});
    for (std::size_t i = 0; i < n_; ++i) {
      const auto& y = m[i];
      const auto& x = truth[i];
      const auto& u = st[i];
      row_.assign({t,
                   x.wind_m_s,
                   u.wind_estimate_m_s,
                   y.rotor_speed_rad_s * kRadSToRpm,
                   y.generator_speed_rad_s * kRadSToRpm,
                   y.electrical_power_w * 1e-3,
                   u.power_reference_w * 1e-3,
                   u.demanded_power_w * 1e-3,
                   u.available_power_w * 1e-3,
                   u.u_w * 1e-3,
                   x.thrust_n * 1e-3,
                   u.thrust_estimate_n * 1e-3,
                   y.pitch_rad * kRadToDeg,
                   cmd[i].pitch_command_rad * kRadToDeg,
                   y.generator_torque_n_m * 1e-3,
                   cmd[i].torque_command_n_m * 1e-3,
                   x.aero_torque_n_m * 1e-3,
                   x.tower_base_moment_n_m * 1e-3,
                   x.tower_top_displacement_m,
                   x.tower_top_velocity_m_s,
                   x.tip_speed_ratio,
                   x.power_coefficient,
                   x.thrust_coefficient,
                   static_cast<double>(u.mode),
                   u.greedy ? 1.0 : 0.0,
                   u.region});
      if (with_limit_[i]) row_.push_back(u.thrust_limit_n * 1e-3);
      result_.turbines[i].append(row_);
    }
  }
  next_step_ = k + 1;
}

FarmRunResult Recorder::finish(const std::vector<transport::ParticipantReport>& reports,
                               bool complete) {
  result_.farm.close_csv();
  for (auto& t : result_.turbines) t.close_csv();
  const double dt = s_.control_step_s;
  const double duration_s = static_cast<double>(std::max(0L, next_step_ - 1)) * dt;
  std::vector<plant::TurbinePlacement> placements;
  for (const auto& t : s_.farm.turbines)
    placements.push_back({t.x_m, t.y_m, t.type->rotor_diameter_m, t.type->hub_height_m});

  // The wake field for the layout plot: each grid point is a one-point probe placed behind the
  // farm's last Cts in its own small model run, so it disturbs nothing else.
  if (n_ <= 30 && next_step_ > 0) {
    const auto a = ambient_at(s_, duration_s);
    double x0 = placements[0].x_m, x1 = x0, y0 = placements[0].y_m, y1 = y0, d = 0;
    for (const auto& p : placements) {
      x0 = std::min(x0, p.x_m), x1 = std::max(x1, p.x_m);
      y0 = std::min(y0, p.y_m), y1 = std::max(y1, p.y_m);
      d = std::max(d, p.rotor_diameter_m);
    }
    x0 -= 3 * d, x1 += 6 * d, y0 -= 3 * d, y1 += 3 * d;
    core::WakeSettings probe_settings = s_.farm.wake;
    probe_settings.rotor_points = 1;
    const int nx = 90, ny = 40;
    std::vector<plant::TurbinePlacement> with_probe = placements;
    with_probe.push_back({0, 0, 1.0, placements[0].hub_height_m});
    Eigen::MatrixXd ct(n_ + 1, n_ + 1);
    for (std::size_t i = 0; i <= n_; ++i)
      for (std::size_t j = 0; j <= n_; ++j) ct(i, j) = j < n_ ? final_ct_[j] : 0.0001;
    for (int iy = 0; iy < ny; ++iy) {
      for (int ix = 0; ix < nx; ++ix) {
        with_probe.back().x_m = x0 + (x1 - x0) * ix / (nx - 1.0);
        with_probe.back().y_m = y0 + (y1 - y0) * iy / (ny - 1.0);
        const plant::WakeModel probe(with_probe, probe_settings);
        const auto sol = probe.evaluate(a, ct);
        result_.wake_field.push_back(
            {with_probe.back().x_m, with_probe.back().y_m, sol.rotor_wind_m_s[n_]});
      }
    }
  }

  // Summary: the farm, then each turbine as in single-turbine runs.
  nlohmann::json j;
  const double mean = next_step_ > 0 ? farm_power_sum_w_ / static_cast<double>(next_step_) : 0.0;
  j["complete"] = complete;
  j["farm"] = {{"turbines", n_},
               {"energy_MWh", farm_energy_j_ / 3.6e6 * 1e-3},
               {"mean_power_MW", mean * 1e-6}};
  if (farm_metrics_) {
    const auto fm = farm_metrics_->metrics();
    j["farm"]["demand_energy_MWh"] = fm.demand_energy_mwh;
    j["farm"]["energy_MWh_after_transient"] = fm.energy_mwh;
    j["farm"]["power_rmse_MW"] = fm.power_rmse_mw;
    j["farm"]["max_abs_error_MW"] = fm.max_abs_error_mw;
    j["farm"]["redistributed_energy_MWh"] = fm.redistributed_energy_mwh;
    j["farm"]["available_at_start_MW"] = available_at_start_w_ * 1e-6;
    j["farm"]["metrics_from_s"] = kMetricsFromS;
    if (fm.pjm_score) {
      j["farm"]["pjm_score"] = {{"accuracy", fm.pjm_score->accuracy},
                                {"delay", fm.pjm_score->delay},
                                {"precision", fm.pjm_score->precision},
                                {"composite", fm.pjm_score->composite}};
    } else {
      j["farm"]["pjm_score"] = nullptr;
    }
  }

  // Rejected samples, per participant and in total (lock-step: a rejected sample never takes
  // the place of the one expected, so a run with rejections computes what a clean one does).
  nlohmann::json rejected = {{"non_finite", 0},      {"out_of_range", 0},
                             {"unknown_turbine", 0}, {"past_step", 0},
                             {"duplicate", 0},       {"foreign_writer", 0},
                             {"total", 0},           {"by_participant", nlohmann::json::array()}};
  const transport::ParticipantReport* plant_report = nullptr;
  std::vector<const transport::ParticipantReport*> agent_report(n_, nullptr);
  for (const auto& r : reports) {
    const std::uint32_t total = r.rejected_non_finite + r.rejected_out_of_range +
                                r.rejected_unknown_turbine + r.rejected_past_step +
                                r.rejected_duplicate + r.rejected_foreign_writer;
    rejected["non_finite"] = rejected["non_finite"].get<long>() + r.rejected_non_finite;
    rejected["out_of_range"] = rejected["out_of_range"].get<long>() + r.rejected_out_of_range;
    rejected["unknown_turbine"] =
        rejected["unknown_turbine"].get<long>() + r.rejected_unknown_turbine;
    rejected["past_step"] = rejected["past_step"].get<long>() + r.rejected_past_step;
    rejected["duplicate"] = rejected["duplicate"].get<long>() + r.rejected_duplicate;
    rejected["foreign_writer"] = rejected["foreign_writer"].get<long>() + r.rejected_foreign_writer;
    rejected["total"] = rejected["total"].get<long>() + total;
    const char* role = r.role == transport::Role::kPlant            ? "plant"
                       : r.role == transport::Role::kAgent          ? "agent"
                       : r.role == transport::Role::kFarmController ? "farm_controller"
                       : r.role == transport::Role::kRecorder       ? "recorder"
                                                                    : "other";
    nlohmann::json p = {
        {"role", role}, {"total", total}, {"foreign_writer", r.rejected_foreign_writer}};
    if (r.role == transport::Role::kAgent) p["turbine"] = r.turbine_id;
    rejected["by_participant"].push_back(p);
    if (r.role == transport::Role::kPlant) plant_report = &r;
    if (r.role == transport::Role::kAgent) {
      for (std::size_t i = 0; i < n_; ++i)
        if (s_.farm.turbines[i].id == r.turbine_id) agent_report[i] = &r;
    }
  }
  j["rejected_samples"] = rejected;

  j["turbines"] = nlohmann::json::array();
  for (std::size_t i = 0; i < n_; ++i) {
    auto t = metrics_[i].json(duration_s);
    t["id"] = s_.farm.turbines[i].id;
    t["type"] = s_.farm.turbines[i].type->name;
    t["x_m"] = s_.farm.turbines[i].x_m;
    t["y_m"] = s_.farm.turbines[i].y_m;
    if (agent_report[i]) {
      t["mode_switches"] = agent_report[i]->mode_switches;
      t["controller_rejections"] = agent_report[i]->controller_rejections;
    } else {
      t["mode_switches"] = nullptr;
      t["controller_rejections"] = nullptr;
    }
    j["turbines"].push_back(t);
  }
  j["duration_s"] = s_.duration_s;
  j["control_step_s"] = s_.control_step_s;
  j["wake_step_s"] = s_.wake_dynamics.wake_step_s;
  j["steps"] = s_.steps;
  j["steps_recorded"] = next_step_;
  if (plant_report) {
    j["solver"] = {{"rhs_evaluations", plant_report->solver_rhs_evaluations},
                   {"internal_steps", plant_report->solver_internal_steps}};
  }
  result_.summary = j;
  return std::move(result_);
}

}  // namespace farm::sim
