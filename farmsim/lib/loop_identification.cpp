#include "farmsim/lib/loop_identification.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "plant/farm_plant.h"
#include "plant/node/closed_loop_trim.h"
#include "recorder/results/turbine_channels.h"
#include "turbine_agent/control/turbine_controller.h"

namespace farm::sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Record {
  std::vector<double> thrust_estimate, thrust, tower_moment, wind_estimate, demand;
  double initial_thrust_estimate = 0, initial_wind_estimate = 0;
};

// The turbine trimmed at the point, the thrust loop open (no limit), P_dem = p_dem(k).
Record simulate(const core::TurbineConfig& turbine, const control::ControllerConfig& cfg,
                const LoopOperatingPoint& op, double dt, long steps,
                const std::function<double(long)>& p_dem) {
  control::TurbineController controller(cfg, turbine, dt);
  plant::TurbineDynamics dyn(turbine);
  const auto trim =
      plant::trim(dyn, operating_law(controller.regulator(), op.demanded_power_w), op.wind_m_s);
  if (!trim.pitching) {
    throw std::runtime_error("identify: " + std::to_string(op.demanded_power_w / 1e6) +
                             " MW is not below the available power at " +
                             std::to_string(op.wind_m_s) + " m/s");
  }
  plant::FarmPlant plant({dyn}, {core::make_constant(op.wind_m_s)});
  plant.reset(0.0, {trim.x.begin(), trim.x.end()});
  controller.initialise(measurement_of(plant.outputs(0)), op.wind_m_s);
  Record r;
  for (long k = 0; k < steps; ++k) {
    const auto y = plant.outputs(0);
    const double p = p_dem(k);
    const auto u = controller.step(measurement_of(y), {p, kInf});
    plant.set_commands(0, u.pitch_command_rad, u.torque_command_n_m);
    if (k == 0) {
      r.initial_thrust_estimate = u.thrust_estimate_n;
      r.initial_wind_estimate = u.wind_estimate_m_s;
    }
    r.thrust_estimate.push_back(u.thrust_estimate_n);
    r.thrust.push_back(y.aero.thrust_n);
    r.tower_moment.push_back(y.tower_base_moment_n_m);
    r.wind_estimate.push_back(u.wind_estimate_m_s);
    r.demand.push_back(p);
    plant.advance_to(static_cast<double>(k + 1) * dt);
  }
  return r;
}

std::vector<std::complex<double>> dft(const std::vector<double>& x, const std::vector<double>& w,
                                      double dt) {
  std::vector<std::complex<double>> out(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    // Recurrence for e^{-j w n dt}, renormalised now and then against drift.
    const std::complex<double> rot = std::polar(1.0, -w[i] * dt);
    std::complex<double> z = 1.0, acc = 0.0;
    for (std::size_t n = 0; n < x.size(); ++n) {
      acc += x[n] * z;
      z *= rot;
      if ((n & 1023) == 1023) z /= std::abs(z);
    }
    out[i] = acc;
  }
  return out;
}

// Impulse response from a step response that starts at 0 (h[-1] = 0), then its DFT.
std::vector<std::complex<double>> response_of_step(const std::vector<double>& h,
                                                   const std::vector<double>& w, double dt) {
  std::vector<double> g(h.size());
  for (std::size_t n = 0; n < h.size(); ++n) g[n] = h[n] - (n > 0 ? h[n - 1] : 0.0);
  return dft(g, w, dt);
}

double overshoot_of(const std::vector<double>& y) {
  const double final_value = y.back();
  if (final_value == 0) return 0;
  double peak = 0;
  for (double v : y) peak = std::max(peak, (v - final_value) / final_value);
  return peak;
}

// Nelder-Mead on a few parameters (unconstrained; the caller maps them to positive values).
template <std::size_t N>
std::array<double, N> minimise(const std::function<double(const std::array<double, N>&)>& f,
                               std::array<double, N> x0, double scale) {
  std::array<std::array<double, N>, N + 1> s;
  std::array<double, N + 1> fs;
  for (std::size_t i = 0; i <= N; ++i) {
    s[i] = x0;
    if (i > 0) s[i][i - 1] += scale;
    fs[i] = f(s[i]);
  }
  for (int it = 0; it < 800; ++it) {
    std::array<std::size_t, N + 1> idx;
    for (std::size_t i = 0; i <= N; ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(), [&](auto a, auto b) { return fs[a] < fs[b]; });
    const std::size_t best = idx[0], worst = idx[N], second = idx[N - 1];
    std::array<double, N> c{};
    for (std::size_t i = 0; i <= N; ++i)
      if (i != worst)
        for (std::size_t d = 0; d < N; ++d) c[d] += s[i][d] / N;
    auto along = [&](double t) {
      std::array<double, N> p;
      for (std::size_t d = 0; d < N; ++d) p[d] = c[d] + t * (s[worst][d] - c[d]);
      return p;
    };
    const auto xr = along(-1.0);
    const double fr = f(xr);
    if (fr < fs[best]) {
      const auto xe = along(-2.0);
      const double fe = f(xe);
      if (fe < fr)
        s[worst] = xe, fs[worst] = fe;
      else
        s[worst] = xr, fs[worst] = fr;
    } else if (fr < fs[second]) {
      s[worst] = xr, fs[worst] = fr;
    } else {
      const auto xc = along(0.5);
      const double fc = f(xc);
      if (fc < fs[worst]) {
        s[worst] = xc, fs[worst] = fc;
      } else {
        for (std::size_t i = 0; i <= N; ++i) {
          if (i == best) continue;
          for (std::size_t d = 0; d < N; ++d) s[i][d] = s[best][d] + 0.5 * (s[i][d] - s[best][d]);
          fs[i] = f(s[i]);
        }
      }
    }
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i <= N; ++i)
    if (fs[i] < fs[best]) best = i;
  return s[best];
}

// Unit-gain step response of the second order + zero at t_n = (n - 1) dt (one step of delay:
// the controller sees the plant before the command of its step acts).
std::vector<double> second_order_step(double tz, double wn, double zeta, double dt, std::size_t n) {
  std::vector<double> y(n, 0.0);
  double x = 0, xd = 0;
  const int sub = 5;
  const double h = dt / sub;
  auto acc = [&](double xx, double vv) { return wn * wn * (1.0 - xx) - 2 * zeta * wn * vv; };
  for (std::size_t k = 1; k < n; ++k) {
    y[k] = x + tz * xd;
    for (int i = 0; i < sub; ++i) {
      const double k1x = xd, k1v = acc(x, xd);
      const double k2x = xd + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, xd + 0.5 * h * k1v);
      const double k3x = xd + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, xd + 0.5 * h * k2v);
      const double k4x = xd + h * k3v, k4v = acc(x + h * k3x, xd + h * k3v);
      x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
      xd += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
  }
  return y;
}

double r_squared(const std::vector<double>& y, const std::vector<double>& m) {
  double mean = 0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(y.size());
  double sse = 0, sst = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    sse += (y[i] - m[i]) * (y[i] - m[i]);
    sst += (y[i] - mean) * (y[i] - mean);
  }
  return sst > 0 ? 1.0 - sse / sst : 0.0;
}

void fit_step(LoopResponse& r, double dt) {
  const auto& h = r.step_thrust_estimate;
  const double k = h.back();
  std::vector<double> y(h.size());
  for (std::size_t i = 0; i < h.size(); ++i) y[i] = h[i] / k;
  auto first = [&](double t_s) {
    std::vector<double> m(y.size(), 0.0);
    for (std::size_t n = 1; n < m.size(); ++n)
      m[n] = 1.0 - std::exp(-static_cast<double>(n - 1) * dt / t_s);
    return m;
  };
  auto sse = [&](const std::vector<double>& m) {
    double s = 0;
    for (std::size_t i = 0; i < y.size(); ++i) s += (y[i] - m[i]) * (y[i] - m[i]);
    return s;
  };
  // One parameter: a scan of log T refined by golden section.
  double best_lt = 0, best = std::numeric_limits<double>::infinity();
  const double lo = std::log(0.05), hi = std::log(200.0);
  for (int i = 0; i <= 200; ++i) {
    const double lt = lo + (hi - lo) * i / 200.0;
    const double e = sse(first(std::exp(lt)));
    if (e < best) best = e, best_lt = lt;
  }
  double a = best_lt - (hi - lo) / 200.0, b = best_lt + (hi - lo) / 200.0;
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 50; ++it) {
    const double c = b - phi * (b - a), d = a + phi * (b - a);
    (sse(first(std::exp(c))) < sse(first(std::exp(d))) ? b : a) =
        (sse(first(std::exp(c))) < sse(first(std::exp(d))) ? d : c);
  }
  const std::array<double, 1> p1{0.5 * (a + b)};
  r.first_order.gain = k;
  r.first_order.time_constant_s = std::exp(p1[0]);
  const auto m1 = first(r.first_order.time_constant_s);
  r.first_order.r_squared = r_squared(y, m1);
  r.first_order.overshoot = 0;
  auto second = [&](const std::array<double, 3>& p) {
    return second_order_step(p[0], std::exp(p[1]), std::exp(p[2]), dt, y.size());
  };
  const auto p2 = minimise<3>([&](const std::array<double, 3>& p) { return sse(second(p)); },
                              {1.0, std::log(0.5), std::log(0.7)}, 0.5);
  r.second_order.gain = k;
  r.second_order.zero_s = p2[0];
  r.second_order.natural_frequency_rad_s = std::exp(p2[1]);
  r.second_order.damping_ratio = std::exp(p2[2]);
  const auto m2 = second(p2);
  r.second_order.r_squared = r_squared(y, m2);
  r.second_order.overshoot = overshoot_of(m2);
}

}  // namespace

LoopResponse identify_loop(const core::TurbineConfig& turbine, const control::ControllerConfig& cfg,
                           const LoopOperatingPoint& op, const LoopIdentificationSetup& su,
                           bool with_chirp) {
  const double dt = su.dt_s;
  LoopResponse r;
  r.point = op;
  for (int i = 0; i < su.frequency_points; ++i) {
    r.w_rad_s.push_back(
        su.min_frequency_rad_s *
        std::pow(su.max_frequency_rad_s / su.min_frequency_rad_s, i / (su.frequency_points - 1.0)));
  }
  // Linearised: central difference of a +d and a -d step at k0.
  const long k0 = 20;
  const long steps = k0 + std::lround(su.step_duration_s / dt);
  const double d = su.relative_step * op.demanded_power_w;
  const auto up = simulate(turbine, cfg, op, dt, steps,
                           [&](long k) { return op.demanded_power_w + (k >= k0 ? d : 0.0); });
  const auto down = simulate(turbine, cfg, op, dt, steps,
                             [&](long k) { return op.demanded_power_w - (k >= k0 ? d : 0.0); });
  r.thrust_estimate_n = up.initial_thrust_estimate;
  r.wind_estimate_m_s = up.initial_wind_estimate;
  auto step_of = [&](const std::vector<double>& a, const std::vector<double>& b) {
    std::vector<double> h;
    for (long k = k0; k < steps; ++k) h.push_back((a[k] - b[k]) / (2.0 * d));
    return h;
  };
  r.step_thrust_estimate = step_of(up.thrust_estimate, down.thrust_estimate);
  for (std::size_t n = 0; n < r.step_thrust_estimate.size(); ++n) r.step_time_s.push_back(n * dt);
  r.thrust_estimate = response_of_step(r.step_thrust_estimate, r.w_rad_s, dt);
  r.thrust = response_of_step(step_of(up.thrust, down.thrust), r.w_rad_s, dt);
  r.tower_moment = response_of_step(step_of(up.tower_moment, down.tower_moment), r.w_rad_s, dt);
  r.wind_estimate = response_of_step(step_of(up.wind_estimate, down.wind_estimate), r.w_rad_s, dt);
  r.step_overshoot = overshoot_of(r.step_thrust_estimate);
  fit_step(r, dt);

  if (with_chirp) {
    const double a = su.chirp_relative_amplitude * op.demanded_power_w;
    const double w0 = su.chirp_from_rad_s, w1 = su.chirp_to_rad_s, t_sweep = su.chirp_duration_s;
    const double taper_s = std::min(60.0, 0.1 * t_sweep);
    const long n_sweep = std::lround(t_sweep / dt);
    const long n_total = n_sweep + std::lround(120.0 / dt);
    std::vector<double> u(n_total, 0.0);
    const double c = t_sweep / std::log(w1 / w0);
    for (long k = 0; k < n_sweep; ++k) {
      const double t = k * dt;
      const double phase = w0 * c * (std::exp(t / c) - 1.0);
      double taper = 1.0;
      if (t < taper_s) taper = 0.5 * (1 - std::cos(std::numbers::pi * t / taper_s));
      if (t > t_sweep - taper_s) {
        taper = 0.5 * (1 - std::cos(std::numbers::pi * (t_sweep - t) / taper_s));
      }
      u[k] = a * taper * std::sin(phase);
    }
    const auto rec =
        simulate(turbine, cfg, op, dt, n_total, [&](long k) { return op.demanded_power_w + u[k]; });
    std::vector<double> y(n_total);
    for (long k = 0; k < n_total; ++k) y[k] = rec.thrust_estimate[k] - rec.initial_thrust_estimate;
    const auto yf = dft(y, r.w_rad_s, dt), uf = dft(u, r.w_rad_s, dt);
    r.chirp_thrust_estimate.resize(r.w_rad_s.size());
    // Smoothed over +/- 8 grid points (about +/- 10 % in frequency): the cross-spectrum over the
    // input's power, which averages out the ripple of a finite sweep's spectrum.
    const std::size_t half = 8;
    for (std::size_t i = 0; i < r.w_rad_s.size(); ++i) {
      std::complex<double> cross = 0.0;
      double power = 0.0;
      for (std::size_t j = i >= half ? i - half : 0; j <= std::min(i + half, r.w_rad_s.size() - 1);
           ++j) {
        cross += yf[j] * std::conj(uf[j]);
        power += std::norm(uf[j]);
      }
      r.chirp_thrust_estimate[i] = cross / power;
      if (r.w_rad_s[i] >= 6 * w0 && r.w_rad_s[i] <= 0.5 * w1) {
        r.chirp_difference = std::max(r.chirp_difference,
                                      std::abs(r.chirp_thrust_estimate[i] - r.thrust_estimate[i]) /
                                          std::abs(r.thrust_estimate[i]));
      }
    }
  }
  return r;
}

std::vector<LoopOperatingPoint> loop_operating_grid(const core::TurbineConfig& turbine,
                                                    const control::ControllerConfig& cfg,
                                                    double from_wind, double to_wind, int levels) {
  const control::TurbineController c(cfg, turbine, 0.05);
  std::vector<LoopOperatingPoint> grid;
  for (double v = from_wind; v <= to_wind + 1e-9; v += 1.0) {
    const double p_av = 0.95 * c.available_power_w(v);
    const double floor = std::max(cfg.thrust.min_demanded_power_w, 0.1 * p_av);
    if (!(p_av > floor)) continue;
    for (int i = 0; i < levels; ++i) {
      grid.push_back({v, floor + (p_av - floor) * i / std::max(levels - 1, 1)});
    }
  }
  return grid;
}

control::ThrustLoopGains thrust_loop_gains(const core::TurbineConfig& turbine,
                                           const control::ControllerConfig& cfg,
                                           const LoopResponse& r, double kp, double ki, double dt) {
  control::ThrustLoopGains k;
  k.kp_w_per_n = kp;
  k.ki_w_per_n_s = ki;
  k.dt_s = dt;
  const control::TurbineController c(cfg, turbine, dt);
  if (c.thrust_map() != nullptr) {
    // At the point the limit holds F_hat on the target: the feed-forward's slope there.
    const double dv = 0.05;
    const auto& map = *c.thrust_map();
    const double f = r.thrust_estimate_n;
    const double p_hi = map.inverse_power_w(f, r.wind_estimate_m_s + dv);
    const double p_lo = map.inverse_power_w(f, r.wind_estimate_m_s - dv);
    if (std::isfinite(p_hi) && std::isfinite(p_lo)) {
      k.feedforward_slope_w_per_m_s = -(p_hi - p_lo) / (2 * dv);
    }
    const double wf = cfg.thrust.feedforward_corner_frequency_rad_s;
    k.feedforward_alpha = wf > 0 ? 1.0 - std::exp(-wf * dt) : 1.0;
  }
  return k;
}

control::SampledLoopMargins thrust_loop_margins(const core::TurbineConfig& turbine,
                                                const control::ControllerConfig& cfg,
                                                const LoopResponse& r, double kp, double ki,
                                                double dt) {
  const auto k = thrust_loop_gains(turbine, cfg, r, kp, ki, dt);
  return control::sampled_loop_margins(
      r.w_rad_s, control::thrust_loop_response(r.w_rad_s, r.thrust_estimate, r.wind_estimate, k));
}

std::vector<ThrustGainDesignPoint> design_thrust_schedule(
    const core::TurbineConfig& turbine, const control::ControllerConfig& cfg,
    const std::vector<LoopResponse>& responses, double dt, const ThrustGainDesignTargets& t) {
  std::vector<double> winds;
  for (const auto& r : responses) {
    if (std::find(winds.begin(), winds.end(), r.point.wind_m_s) == winds.end()) {
      winds.push_back(r.point.wind_m_s);
    }
  }
  std::sort(winds.begin(), winds.end());
  const auto log_grid = [&](double from, double to) {
    std::vector<double> g(static_cast<std::size_t>(t.grid_points));
    for (int i = 0; i < t.grid_points; ++i) {
      g[i] = from * std::pow(to / from, static_cast<double>(i) / (t.grid_points - 1));
    }
    return g;
  };
  std::vector<double> kps = log_grid(t.kp_from_w_per_n, t.kp_to_w_per_n);
  kps.insert(kps.begin(), 0.0);
  const std::vector<double> kis = log_grid(t.ki_from_w_per_n_s, t.ki_to_w_per_n_s);
  const double gm_need = t.gm_min_db + t.allowance_db, pm_need = t.pm_min_deg + t.allowance_deg;
  const double wc_max =
      t.max_crossover_rad_s > 0 ? t.max_crossover_rad_s
      : cfg.down_regulator.operating_point_gains
          ? control::PowerDownRegulator(cfg, turbine, dt).placed_pitch_natural_frequency_rad_s()
          : std::numeric_limits<double>::infinity();
  std::vector<ThrustGainDesignPoint> design;
  for (const double v : winds) {
    // The feed-forward's part of each point's loop does not depend on K_P, K_I: the point's
    // gains (slope, filter) are taken once and only K_P, K_I varied.
    std::vector<const LoopResponse*> rs;
    std::vector<control::ThrustLoopGains> ks;
    std::vector<double> ms_ceiling;
    for (const auto& r : responses) {
      if (r.point.wind_m_s != v) continue;
      rs.push_back(&r);
      ks.push_back(thrust_loop_gains(turbine, cfg, r, 0.0, 0.0, dt));
      // M_s with the feed-forward alone: the ceiling never asks the PI to do better than that.
      ms_ceiling.push_back(
          std::max(t.max_sensitivity,
                   1.05 * control::sampled_loop_margins(
                              r.w_rad_s, control::thrust_loop_response(r.w_rad_s, r.thrust_estimate,
                                                                       r.wind_estimate, ks.back()))
                              .sensitivity_peak));
    }
    ThrustGainDesignPoint best;
    best.wind_m_s = v;
    best.points = rs.size();
    double best_crossover = -1.0;
    for (const double ki : kis) {
      for (const double kp : kps) {
        control::SampledLoopMargins worst;
        worst.gain_margin_db = worst.phase_margin_deg = worst.crossover_rad_s = kInf;
        bool ok = true;
        for (std::size_t j = 0; j < rs.size() && ok; ++j) {
          auto k = ks[j];
          k.kp_w_per_n = kp;
          k.ki_w_per_n_s = ki;
          const auto loop = control::thrust_loop_response(rs[j]->w_rad_s, rs[j]->thrust_estimate,
                                                          rs[j]->wind_estimate, k);
          auto m = control::sampled_loop_margins(rs[j]->w_rad_s, loop);
          if (m.crossover_rad_s == 0 && std::abs(loop.front()) < 1) {
            m.crossover_rad_s = rs[j]->w_rad_s.front() * std::abs(loop.front());
          }
          ok = m.gain_margin_db >= gm_need && m.phase_margin_deg >= pm_need &&
               m.sensitivity_peak <= ms_ceiling[j] && m.crossover_rad_s <= wc_max;
          worst.gain_margin_db = std::min(worst.gain_margin_db, m.gain_margin_db);
          worst.phase_margin_deg = std::min(worst.phase_margin_deg, m.phase_margin_deg);
          worst.crossover_rad_s = std::min(worst.crossover_rad_s, m.crossover_rad_s);
          worst.sensitivity_peak = std::max(worst.sensitivity_peak, m.sensitivity_peak);
        }
        if (ok && worst.crossover_rad_s > best_crossover) {
          best_crossover = worst.crossover_rad_s;
          best.kp_w_per_n = kp;
          best.ki_w_per_n_s = ki;
          best.worst = worst;
        }
      }
    }
    if (best_crossover < 0) {
      char what[200];
      std::snprintf(what, sizeof what,
                    "identify: no thrust-loop gains of the design grid give GM >= %.1f dB, PM >= "
                    "%.1f deg and M_s <= %.2f at %.1f m/s",
                    gm_need, pm_need, t.max_sensitivity, v);
      throw std::runtime_error(what);
    }
    design.push_back(best);
  }
  return design;
}

}  // namespace farm::sim
