#include "farmsim/lib/farm_simulation.h"

#include <spdlog/spdlog.h>
#include <xxhash.h>

#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "farm_controller/dispatch/farm_controller.h"
#include "farm_controller/dispatch/pjm_score.h"
#include "farmsim/lib/simulation.h"
#include "farmsim/lib/summary.h"
#include "farmsim/lib/turbine_channels.h"
#include "plant/farm_plant.h"
#include "plant/inflow/farm_turbulence.h"
#include "plant/inflow/waked_wind.h"

namespace farm::sim {

std::uint64_t FarmRunResult::hash() const {
  std::uint64_t h[2];
  XXH3_state_t* st = XXH3_createState();
  XXH3_64bits_reset(st);
  h[0] = farm.hash();
  XXH3_64bits_update(st, &h[0], sizeof h[0]);
  for (const auto& t : turbines) {
    h[1] = t.hash();
    XXH3_64bits_update(st, &h[1], sizeof h[1]);
  }
  const std::uint64_t out = XXH3_64bits_digest(st);
  XXH3_freeState(st);
  return out;
}

namespace {
// The limit at control step k (t = k dt); none before its first step.
double thrust_limit_at(const TurbineReferenceSignals& r, long k, double t) {
  if (!r.thrust_limit_n || k < r.thrust_limit_from_step)
    return std::numeric_limits<double>::infinity();
  return r.thrust_limit_n->at(t);
}

core::AmbientConditions ambient_at(const FarmScenario& s, double t) {
  core::AmbientConditions a = s.farm.ambient;
  a.wind_speed_m_s = s.wind_speed_m_s->at(t);
  a.direction_deg = std::fmod(std::fmod(s.wind_direction_deg->at(t), 360.0) + 360.0, 360.0);
  a.turbulence_intensity = s.turbulence_intensity;
  return a;
}
}  // namespace

FarmRunResult run_farm_scenario(const FarmScenario& s,
                                const std::function<void(long, long)>& progress) {
  const double dt = s.control_step_s;
  const std::size_t n = s.farm.turbines.size();

  std::vector<plant::TurbinePlacement> placements;
  std::vector<plant::TurbineDynamics> dynamics;
  std::vector<std::unique_ptr<control::TurbineController>> controllers;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = s.farm.turbines[i];
    placements.push_back({t.x_m, t.y_m, t.type->rotor_diameter_m, t.type->hub_height_m});
    dynamics.emplace_back(*t.type->dynamics);
    controllers.push_back(
        std::make_unique<control::TurbineController>(s.controllers[i], *t.type->dynamics, dt));
  }
  plant::DynamicWakeCoupling coupling(plant::WakeModel(placements, s.farm.wake), s.wake_dynamics);

  // Ambient rotor-effective wind per turbine: uniform (possibly stepped) or coherent turbulence.
  std::vector<core::SignalPtr> ambient;
  if (s.turbulent) {
    plant::FarmTurbulenceParameters p;
    p.mean_wind_m_s = s.wind_speed_m_s->at(0.0);
    p.turbulence_intensity = s.turbulence_intensity;
    p.length_scale_m = s.turbulence_length_scale_m;
    p.direction_deg = ambient_at(s, 0.0).direction_deg;
    for (const auto& t : s.farm.turbines) {
      p.x_m.push_back(t.x_m);
      p.y_m.push_back(t.y_m);
      p.rotor_radius_m.push_back(0.5 * t.type->rotor_diameter_m);
    }
    p.duration_s = s.duration_s;
    p.dt_s = dt;
    p.seed = s.seed;
    ambient = plant::make_farm_turbulence(p);
  } else {
    ambient.assign(n, s.wind_speed_m_s);
  }

  // Steady start of the whole farm.
  const core::AmbientConditions a0 = ambient_at(s, 0.0);
  auto trim_at = [&](std::size_t i, double wind) {
    return trim_closed_loop(dynamics[i], *controllers[i], wind, s.references[i].power_w->at(0.0),
                            thrust_limit_at(s.references[i], 0, 0.0));
  };
  std::vector<std::optional<std::pair<double, ClosedLoopTrim>>> steady_trims(n);
  const plant::WakeSolution steady = coupling.model().evaluate_steady(a0, [&](int i, double u) {
    steady_trims[i].emplace(u, trim_at(static_cast<std::size_t>(i), u));
    return steady_trims[i]->second.state.outputs.aero.ct;
  });
  std::vector<std::shared_ptr<double>> ratios;
  std::vector<core::SignalPtr> winds;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = steady.rotor_wind_m_s[i] /
                     coupling.model().free_stream_rotor_wind_m_s(a0, static_cast<int>(i));
    ratios.push_back(std::make_shared<double>(r));
    winds.push_back(std::make_shared<plant::WakedWind>(ambient[i], ratios.back()));
  }
  plant::FarmPlant plant(dynamics, winds);
  std::vector<double> x0;
  std::vector<double> ct0;
  std::vector<ClosedLoopTrim> starts;
  for (std::size_t i = 0; i < n; ++i) {
    // The steady solve trimmed each turbine at its rotor wind; with turbulence or shear the wind
    // at t = 0 differs from it and the turbine is trimmed again where it really starts.
    const double w0 = winds[i]->at(0.0);
    starts.push_back(steady_trims[i] && steady_trims[i]->first == w0 ? steady_trims[i]->second
                                                                     : trim_at(i, w0));
    x0.insert(x0.end(), starts.back().state.x.begin(), starts.back().state.x.end());
    ct0.push_back(starts.back().state.outputs.aero.ct);
  }
  plant.reset(0.0, x0);
  for (std::size_t i = 0; i < n; ++i) {
    controllers[i]->initialise(measurement_of(plant.outputs(static_cast<int>(i))),
                               winds[i]->at(0.0), starts[i].u_w);
  }
  coupling.initialise(0.0, ct0);

  // The farm controller, when configured, replaces the scenario's references: its outputs at
  // step k take effect from step k + 1 (the lock-step rule), greedy and unlimited before the first.
  std::optional<farmctl::FarmController> fc;
  std::vector<double> fc_power_w(n), fc_limit_n(n, std::numeric_limits<double>::infinity());
  double fc_demand_w = 0, fc_redistributed_w = 0;
  std::vector<double> demand_series_w, power_series_w, redistributed_series_w;
  if (s.farm_controller) {
    std::vector<double> rated;
    for (const auto& t : s.farm.turbines)
      rated.push_back(t.type->dynamics->generator.rated_power_w);
    fc.emplace(farmctl::FarmController::Parameters{*s.farm_controller, rated, dt});
    fc_power_w = rated;
  }

  FarmRunResult result{TimeSeries({"Time_s", "FarmPwr_kW", "FarmPwrRef_kW", "FarmPwrAvail_kW",
                                   "FarmDemand_kW", "AmbWind_m_s", "WindDir_deg"}),
                       {},
                       {},
                       {}};
  std::vector<TurbineMetrics> metrics(n, TurbineMetrics(dt));
  double farm_energy_j = 0, farm_power_sum_w = 0, last_farm_power_w = 0;
  std::vector<bool> with_limit(n);
  for (std::size_t i = 0; i < n; ++i) {
    with_limit[i] = static_cast<bool>(s.references[i].thrust_limit_n);
    result.turbines.emplace_back(turbine_channel_names(with_limit[i]));
  }

  std::vector<double> row;
  std::vector<control::TurbineControllerOutputs> outs(n);
  std::vector<plant::TurbineOutputs> ys(n);
  for (long k = 0; k <= s.steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (k > 0 && k % s.wake_every == 0) {
      const auto& r = coupling.update(t, ambient_at(s, t));
      for (std::size_t i = 0; i < n; ++i) *ratios[i] = r[i];
    }
    double p_farm = 0, p_ref = 0, p_av = 0;
    for (std::size_t i = 0; i < n; ++i) {
      ys[i] = plant.outputs(static_cast<int>(i));
      const control::TurbineReferences ref =
          fc ? control::TurbineReferences{fc_power_w[i], fc_limit_n[i]}
             : control::TurbineReferences{s.references[i].power_w->at(t),
                                          thrust_limit_at(s.references[i], k, t)};
      outs[i] = controllers[i]->step(measurement_of(ys[i]), ref);
      for (const auto& e : controllers[i]->take_events()) {
        spdlog::warn("turbine {}, step {}: rejected {} (got {})", i + 1, e.step, e.what, e.value);
      }
      plant.set_commands(static_cast<int>(i), outs[i].pitch_command_rad,
                         outs[i].torque_command_n_m);
      coupling.filter_ct(static_cast<int>(i), ys[i].aero.ct, dt);
      metrics[i].add(ys[i].electrical_power_w, ys[i].aero.thrust_n, outs[i].thrust_estimate_n,
                     ys[i].tower_base_moment_n_m, ys[i].pitch_rad,
                     plant.wind_m_s(static_cast<int>(i)), outs[i].wind_estimate_m_s,
                     outs[i].thrust_limit_n);
      p_farm += ys[i].electrical_power_w;
      p_ref += outs[i].power_reference_w;
      p_av += outs[i].available_power_w;
    }
    if (fc && fc->is_dispatch_step(k)) {
      farmctl::FarmController::Inputs in;
      in.step = k;
      for (std::size_t i = 0; i < n; ++i) {
        in.turbines.push_back({ys[i].electrical_power_w, outs[i].available_power_w,
                               static_cast<farmctl::TurbineMode>(outs[i].mode), k, true});
      }
      const auto o = fc->step(in);
      for (std::size_t i = 0; i < n; ++i) {
        fc_power_w[i] = o.dispatch.turbines[i].power_reference_w;
        fc_limit_n[i] = o.dispatch.turbines[i].thrust_limit_n;
      }
      fc_demand_w = o.demand.demand_w;
      fc_redistributed_w = o.dispatch.redistributed_w;
      for (const auto& e : fc->take_events()) {
        spdlog::warn("farm controller, step {}: {} (turbine index {}, value {})", e.step, e.what,
                     e.turbine, e.value);
      }
    }
    if (fc) {
      demand_series_w.push_back(fc_demand_w);
      power_series_w.push_back(p_farm);
      redistributed_series_w.push_back(fc_redistributed_w);
    }
    if (k > 0) farm_energy_j += 0.5 * (p_farm + last_farm_power_w) * dt;
    farm_power_sum_w += p_farm;
    last_farm_power_w = p_farm;
    if (k % s.output_every == 0) {
      const auto a = ambient_at(s, t);
      result.farm.append({t, p_farm * 1e-3, p_ref * 1e-3, p_av * 1e-3, fc_demand_w * 1e-3,
                          a.wind_speed_m_s, a.direction_deg});
      for (std::size_t i = 0; i < n; ++i) {
        row.clear();
        append_turbine_row(
            row, t, plant.wind_m_s(static_cast<int>(i)), ys[i],
            plant.state()[i * plant::TurbineState::kSize + plant::TurbineState::kTowerTopVel],
            outs[i], with_limit[i]);
        result.turbines[i].append(row);
      }
    }
    if (k < s.steps) plant.advance_to(static_cast<double>(k + 1) * dt);
    if (progress) progress(k, s.steps);
  }

  // The wake field for the layout plot: each grid point is a one-point probe placed behind the
  // farm's final (filtered) Cts in its own small model run, so it disturbs nothing else.
  if (n <= 30) {
    const auto a = ambient_at(s, s.duration_s);
    double x0 = placements[0].x_m, x1 = x0, y0 = placements[0].y_m, y1 = y0, d = 0;
    for (const auto& p : placements) {
      x0 = std::min(x0, p.x_m), x1 = std::max(x1, p.x_m);
      y0 = std::min(y0, p.y_m), y1 = std::max(y1, p.y_m);
      d = std::max(d, p.rotor_diameter_m);
    }
    x0 -= 3 * d, x1 += 6 * d, y0 -= 3 * d, y1 += 3 * d;
    core::WakeSettings probe_settings = s.farm.wake;
    probe_settings.rotor_points = 1;
    const int nx = 90, ny = 40;
    std::vector<plant::TurbinePlacement> with_probe = placements;
    with_probe.push_back({0, 0, 1.0, placements[0].hub_height_m});
    Eigen::MatrixXd ct(n + 1, n + 1);
    for (std::size_t i = 0; i <= n; ++i)
      for (std::size_t j = 0; j <= n; ++j) ct(i, j) = j < n ? coupling.filtered_ct()[j] : 0.0001;
    for (int iy = 0; iy < ny; ++iy) {
      for (int ix = 0; ix < nx; ++ix) {
        with_probe.back().x_m = x0 + (x1 - x0) * ix / (nx - 1.0);
        with_probe.back().y_m = y0 + (y1 - y0) * iy / (ny - 1.0);
        const plant::WakeModel probe(with_probe, probe_settings);
        const auto sol = probe.evaluate(a, ct);
        result.wake_field.push_back(
            {with_probe.back().x_m, with_probe.back().y_m, sol.rotor_wind_m_s[n]});
      }
    }
  }

  // Summary: the farm, then each turbine as in single-turbine runs.
  nlohmann::json j;
  const double mean = farm_power_sum_w / static_cast<double>(s.steps + 1);
  const double e_kwh = farm_energy_j / 3.6e6;
  j["farm"] = {{"turbines", n}, {"energy_MWh", e_kwh * 1e-3}, {"mean_power_MW", mean * 1e-6}};
  if (fc) {
    // Tracking metrics after the start-up transient (the first dispatch moves every turbine
    // from greedy to its share): from 60 s on.
    const auto fm = farmctl::compute_farm_metrics(
        {dt, demand_series_w, power_series_w, redistributed_series_w}, {60.0, {}});
    j["farm"]["demand_energy_MWh"] = fm.demand_energy_mwh;
    j["farm"]["energy_MWh_after_transient"] = fm.energy_mwh;
    j["farm"]["power_rmse_MW"] = fm.power_rmse_mw;
    j["farm"]["max_abs_error_MW"] = fm.max_abs_error_mw;
    j["farm"]["redistributed_energy_MWh"] = fm.redistributed_energy_mwh;
    j["farm"]["available_at_start_MW"] = fc->demand().state().available_at_start_w * 1e-6;
    j["farm"]["metrics_from_s"] = 60.0;
    if (fm.pjm_score) {
      j["farm"]["pjm_score"] = {{"accuracy", fm.pjm_score->accuracy},
                                {"delay", fm.pjm_score->delay},
                                {"precision", fm.pjm_score->precision},
                                {"composite", fm.pjm_score->composite}};
    } else {
      j["farm"]["pjm_score"] = nullptr;
    }
  }
  j["turbines"] = nlohmann::json::array();
  for (std::size_t i = 0; i < n; ++i) {
    auto t = metrics[i].json(s.duration_s);
    t["id"] = s.farm.turbines[i].id;
    t["type"] = s.farm.turbines[i].type->name;
    t["x_m"] = s.farm.turbines[i].x_m;
    t["y_m"] = s.farm.turbines[i].y_m;
    t["mode_switches"] = controllers[i]->mode_switches();
    t["rejected_references"] = controllers[i]->rejected_references();
    j["turbines"].push_back(t);
  }
  j["duration_s"] = s.duration_s;
  j["control_step_s"] = s.control_step_s;
  j["wake_step_s"] = s.wake_dynamics.wake_step_s;
  j["steps"] = s.steps;
  j["solver"] = {{"rhs_evaluations", plant.integrator().rhs_evaluations()},
                 {"internal_steps", plant.integrator().internal_steps()}};
  result.summary = j;
  return result;
}

}  // namespace farm::sim
