#include "turbine_agent/control/steady_thrust_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace farm::control {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// Root of a decreasing f on [lo, hi] with f(lo) >= 0 >= f(hi): Illinois regula falsi, which keeps
// the bracket and converges superlinearly (about 8 evaluations here, against 60 of a bisection:
// the map is built once per controller, 45 winds x 48 powers).
template <typename F>
double bisect(F f, double lo, double hi) {
  double f_lo = f(lo), f_hi = f(hi);
  int side = 0;
  for (int i = 0; i < 60; ++i) {
    if (f_lo == f_hi) break;
    const double x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    const double fx = f(x);
    if (fx == 0.0 || hi - lo <= 1e-12 * (1.0 + std::abs(x))) return x;
    if (fx > 0) {
      lo = x, f_lo = fx;
      if (side == -1) f_hi *= 0.5;
      side = -1;
    } else {
      hi = x, f_hi = fx;
      if (side == 1) f_lo *= 0.5;
      side = 1;
    }
    if (std::abs(fx) < 1e-12) return x;
  }
  return 0.5 * (lo + hi);
}
}  // namespace

SteadyThrustMap::SteadyThrustMap(const Parameters& p, const PowerDownRegulator& reg)
    : p_(p), regulator_(reg) {
  if (!p_.performance) throw std::invalid_argument("SteadyThrustMap: no performance surface");
  if (!(p_.wind_step_m_s > 0) || !(p_.max_wind_m_s > p_.min_wind_m_s) || p_.power_points < 4) {
    throw std::invalid_argument("SteadyThrustMap: bad grid");
  }
  winds_ = static_cast<std::size_t>(
               std::lround((p_.max_wind_m_s - p_.min_wind_m_s) / p_.wind_step_m_s)) +
           1;
  columns_.resize(winds_);
}

const SteadyThrustMap::Column& SteadyThrustMap::column(std::size_t i) const {
  if (!columns_[i]) columns_[i] = build_column(p_.min_wind_m_s + p_.wind_step_m_s * i);
  return *columns_[i];
}

std::pair<std::size_t, double> SteadyThrustMap::bracket(double v) const {
  const double x =
      std::clamp((v - p_.min_wind_m_s) / p_.wind_step_m_s, 0.0, static_cast<double>(winds_ - 1));
  const std::size_t i = std::min(static_cast<std::size_t>(x), winds_ - 2);
  return {i, x - static_cast<double>(i)};
}

SteadyThrustMap::Column SteadyThrustMap::build_column(double v) const {
  const auto& reg = regulator_;
  const auto& s = *p_.performance;
  const double area = std::numbers::pi * p_.rotor_radius_m * p_.rotor_radius_m;
  const double half_rho_a = 0.5 * p_.air_density_kg_m3 * area;
  const double n = p_.gearbox_ratio, eta = p_.generator_efficiency, r = p_.rotor_radius_m;
  const double w_cut_in = reg.torque_law().parameters().cut_in_generator_speed_rad_s;
  const double w_set = reg.config().pitch.setpoint_generator_speed_rad_s;
  const double rated = reg.rated_power_w();
  const double fine = p_.fine_pitch_rad, max_pitch = p_.max_pitch_rad;
  const double q = half_rho_a * v * v * v;
  auto thrust_at = [&](double pitch, double w_g) {
    return p_.calibration * half_rho_a * v * v * s.ct(pitch, w_g / n * r / v);
  };
  // The pitch that makes P at omega_ref(P); NaN if even fine pitch cannot.
  auto pitch_for = [&](double power_w, double w_g) {
    const double tsr = w_g / n * r / v;
    const double cp_target = power_w / (eta * q);
    if (s.cp(fine, tsr) < cp_target) return std::numeric_limits<double>::quiet_NaN();
    if (s.cp(max_pitch, tsr) > cp_target) return max_pitch;
    return bisect([&](double th) { return s.cp(th, tsr) - cp_target; }, fine, max_pitch);
  };
  // Greedy balance under the torque law at fine pitch (rated power, pitching, above rated).
  auto balance = [&](double w_g) {
    const double w_r = w_g / n;
    const double tau_a = q * s.cp(fine, w_r * r / v) / w_r;
    return tau_a - n * reg.torque_law().below_rated(w_g);
  };
  Column c;
  double p_greedy, f_greedy;
  if (balance(w_set) >= 0) {
    p_greedy = rated;
    const double th = pitch_for(rated, w_set);
    f_greedy = thrust_at(std::isnan(th) ? fine : th, w_set);
  } else if (balance(w_cut_in * 1.001) <= 0) {
    p_greedy = 0, f_greedy = 0;  // below cut-in: nothing to regulate
  } else {
    const double w_g = bisect(balance, w_cut_in * 1.001, w_set);
    p_greedy = reg.law_power_w(w_g);
    f_greedy = thrust_at(fine, w_g);
  }
  c.greedy_thrust_n = f_greedy;
  for (int k = 1; k <= p_.power_points && p_greedy > 0; ++k) {
    const double power = p_greedy * k / p_.power_points;
    const double w_g = reg.speed_reference_rad_s(power);
    const double th = pitch_for(power, w_g);
    c.power_w.push_back(power);
    c.thrust_n.push_back(std::isnan(th) ? f_greedy : thrust_at(th, w_g));
  }
  if (!c.power_w.empty()) c.thrust_n.back() = f_greedy;  // the onset of greedy operation
  return c;
}

double SteadyThrustMap::column_inverse(const Column& c, double f) const {
  if (c.power_w.empty()) return kInf;
  if (f >= c.greedy_thrust_n) return kInf;
  // From the top down: the first point at or below F, then linear between it and the next.
  for (std::size_t i = c.power_w.size(); i-- > 0;) {
    if (c.thrust_n[i] <= f) {
      if (i + 1 == c.power_w.size()) return c.power_w[i];
      const double w = (f - c.thrust_n[i]) / (c.thrust_n[i + 1] - c.thrust_n[i]);
      return c.power_w[i] + w * (c.power_w[i + 1] - c.power_w[i]);
    }
  }
  return c.power_w.front() * std::max(f, 0.0) / c.thrust_n.front();
}

double SteadyThrustMap::inverse_power_w(double f, double v) const {
  const auto [i, w] = bracket(v);
  const Column& a = column(i);
  const Column& b = column(i + 1);
  const double greedy_f = (1 - w) * a.greedy_thrust_n + w * b.greedy_thrust_n;
  if (f >= greedy_f) return kInf;
  const auto finite_or_greedy = [this](const Column& c, double f_) {
    const double p = column_inverse(c, f_);
    return std::isinf(p) ? (c.power_w.empty() ? 0.0 : c.power_w.back()) : p;
  };
  return (1 - w) * finite_or_greedy(a, f) + w * finite_or_greedy(b, f);
}

double SteadyThrustMap::greedy_power_w(double v) const {
  const auto [i, w] = bracket(v);
  const auto last = [](const Column& c) { return c.power_w.empty() ? 0.0 : c.power_w.back(); };
  return (1 - w) * last(column(i)) + w * last(column(i + 1));
}

double SteadyThrustMap::thrust_n(double v, double power) const {
  const auto [i, w] = bracket(v);
  const auto at = [power](const Column& c) {
    if (c.power_w.empty()) return 0.0;
    if (power >= c.power_w.back()) return c.greedy_thrust_n;
    const auto it = std::upper_bound(c.power_w.begin(), c.power_w.end(), power);
    if (it == c.power_w.begin()) return c.thrust_n.front() * power / c.power_w.front();
    const std::size_t k = static_cast<std::size_t>(it - c.power_w.begin());
    const double u = (power - c.power_w[k - 1]) / (c.power_w[k] - c.power_w[k - 1]);
    return c.thrust_n[k - 1] + u * (c.thrust_n[k] - c.thrust_n[k - 1]);
  };
  return (1 - w) * at(column(i)) + w * at(column(i + 1));
}

}  // namespace farm::control
