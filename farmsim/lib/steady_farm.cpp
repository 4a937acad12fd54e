#include "farmsim/lib/steady_farm.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>

#include "core/config/input_file.h"
#include "farmsim/lib/simulation.h"
#include "plant/trim/steady_state.h"
#include "plant/wake/wake_model.h"
#include "turbine_agent/control/baseline_controller.h"

namespace farm::sim {

namespace {
double interp(const std::vector<double>& x, const std::vector<double>& y, double u,
              double outside) {
  if (x.empty() || u < x.front() || u > x.back()) return outside;
  const auto it = std::upper_bound(x.begin(), x.end(), u);
  if (it == x.end()) return y.back();
  const std::size_t i = static_cast<std::size_t>(it - x.begin());
  const double f = (u - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + f * (y[i] - y[i - 1]);
}
}  // namespace

double SteadyCurve::power_at(double u) const {
  return interp(wind_m_s, power_w, u, 0.0);
}
double SteadyCurve::ct_at(double u) const {
  return std::clamp(interp(wind_m_s, ct, u, 0.0001), 0.0001, 0.9999);
}

SteadyCurve steady_curve(const core::FarmTurbineType& type,
                         const control::ControllerConfig* controller) {
  SteadyCurve c;
  if (type.table) {
    c.wind_m_s = type.table->wind_speed_m_s;
    c.power_w = type.table->power_w;
    c.ct = type.table->thrust_coefficient;
    return c;
  }
  if (!type.dynamics || !controller) {
    throw std::invalid_argument("steady: turbine type '" + type.name +
                                "' has neither a power/thrust table nor a controller");
  }
  const control::BaselineController baseline(*controller, *type.dynamics, 0.05);
  const plant::TurbineDynamics dyn(*type.dynamics);
  const auto law = baseline_operating_law(baseline);
  for (int k = 30; k <= 250; ++k) {
    const double u = 0.1 * k;
    try {
      const auto st = plant::trim(dyn, law, u);
      c.wind_m_s.push_back(u);
      c.power_w.push_back(st.outputs.electrical_power_w);
      c.ct.push_back(st.outputs.aero.ct);
    } catch (const std::runtime_error&) {
      // no operating point at this wind (below cut-in): not part of the curve
    }
  }
  return c;
}

std::vector<SteadyRow> evaluate_steady_farm(const core::FarmConfig& farm,
                                            const std::vector<double>& speeds,
                                            const std::vector<double>& directions, double ti,
                                            const std::string& model,
                                            const std::filesystem::path& controller_dir) {
  const auto ctrl_dir = controller_dir.empty()
                            ? (farm.file.parent_path() / ".." / "controllers").lexically_normal()
                            : controller_dir;
  std::map<const core::FarmTurbineType*, SteadyCurve> curves;
  std::vector<const SteadyCurve*> curve_of;
  std::vector<plant::TurbinePlacement> placements;
  for (const auto& t : farm.turbines) {
    auto it = curves.find(t.type.get());
    if (it == curves.end()) {
      std::optional<control::ControllerConfig> ctrl;
      if (!t.type->table) {
        ctrl =
            control::load_controller_config(ctrl_dir / (t.type->name + ".yaml"), *t.type->dynamics);
      }
      it = curves.emplace(t.type.get(), steady_curve(*t.type, ctrl ? &*ctrl : nullptr)).first;
    }
    curve_of.push_back(&it->second);
    placements.push_back({t.x_m, t.y_m, t.type->rotor_diameter_m, t.type->hub_height_m});
  }
  core::WakeSettings wake = farm.wake;
  if (!model.empty() && model != wake.velocity_model) {
    // Another velocity model brings its own turbulence model (FLORIS pairs them so).
    wake.velocity_model = model;
    wake.turbulence_model = model == "empirical_gauss" ? "wake_induced_mixing" : "crespo_hernandez";
  }
  const plant::WakeModel wm(placements, wake);

  std::vector<SteadyRow> rows;
  for (double u : speeds) {
    for (double d : directions) {
      core::AmbientConditions a = farm.ambient;
      a.wind_speed_m_s = u;
      a.direction_deg = d;
      a.turbulence_intensity = ti;
      const auto sol =
          wm.evaluate_steady(a, [&](int i, double v) { return curve_of[i]->ct_at(v); });
      for (std::size_t i = 0; i < farm.turbines.size(); ++i) {
        const double v = sol.rotor_wind_m_s[i];
        rows.push_back({u, d, farm.turbines[i].id, farm.turbines[i].x_m, farm.turbines[i].y_m, v,
                        curve_of[i]->power_at(sol.power_wind_m_s[i]) * 1e-3, curve_of[i]->ct_at(v),
                        sol.turbulence_intensity[i]});
      }
    }
  }
  return rows;
}

std::vector<double> parse_sweep(const std::string& text) {
  auto number = [&](const std::string& s) {
    std::size_t pos = 0;
    double v = 0;
    try {
      v = std::stod(s, &pos);
    } catch (const std::exception&) {
      pos = 0;
    }
    if (pos != s.size() || !std::isfinite(v)) {
      throw std::invalid_argument("expected a number or start:stop:step, got '" +
                                  core::printable_excerpt(text) + "'");
    }
    return v;
  };
  const auto c1 = text.find(':');
  if (c1 == std::string::npos) return {number(text)};
  const auto c2 = text.find(':', c1 + 1);
  if (c2 == std::string::npos)
    throw std::invalid_argument("expected start:stop:step, got '" + core::printable_excerpt(text) +
                                "'");
  const double a = number(text.substr(0, c1)), b = number(text.substr(c1 + 1, c2 - c1 - 1)),
               step = number(text.substr(c2 + 1));
  if (!(step > 0) || b < a)
    throw std::invalid_argument("expected start <= stop and step > 0 in '" +
                                core::printable_excerpt(text) + "'");
  // Counted before anything is allocated: a sweep is at most kMaxSweepPoints values.
  const double points = std::floor((b - a) / step + 1e-9) + 1;
  if (!(points <= static_cast<double>(kMaxSweepPoints)))
    throw std::invalid_argument("'" + core::printable_excerpt(text) + "' is " +
                                std::to_string(points) + " points, more than the " +
                                std::to_string(kMaxSweepPoints) + " a sweep may have");
  std::vector<double> v;
  const long n = static_cast<long>(points) - 1;
  for (long k = 0; k <= n; ++k) {
    const double x = a + static_cast<double>(k) * step;
    v.push_back(x);
  }
  return v;
}

}  // namespace farm::sim
