#include "plant/wake/dynamic_wake_coupling.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace farm::plant {

DynamicWakeCoupling::DynamicWakeCoupling(WakeModel model, DynamicWakeSettings settings)
    : model_(std::move(model)),
      settings_(settings),
      ct_filtered_(static_cast<std::size_t>(model_.size()), 0.0),
      buffers_(static_cast<std::size_t>(model_.size())),
      ct_seen_(model_.size(), model_.size()),
      ratios_(static_cast<std::size_t>(model_.size()), 1.0) {
  if (!(settings_.wake_step_s > 0) || !(settings_.ct_filter_time_constant_s > 0) ||
      !(settings_.advection_factor > 0)) {
    throw std::invalid_argument("DynamicWakeCoupling: wake step, filter and advection factor > 0");
  }
}

void DynamicWakeCoupling::initialise(double t_s, const std::vector<double>& ct) {
  if (static_cast<int>(ct.size()) != model_.size()) {
    throw std::invalid_argument("DynamicWakeCoupling: one Ct per turbine expected");
  }
  ct_filtered_ = ct;
  for (std::size_t j = 0; j < ct.size(); ++j) {
    buffers_[j].clear();
    buffers_[j].emplace_back(t_s, ct[j]);
  }
}

void DynamicWakeCoupling::filter_ct(int i, double ct, double dt_s) {
  // Exact discretisation of dCt_f/dt = (Ct - Ct_f) / T_f over one step with Ct held.
  if (dt_s != filter_dt_s_) {  // the control step is fixed: computed once
    filter_dt_s_ = dt_s;
    filter_gain_ = 1.0 - std::exp(-dt_s / settings_.ct_filter_time_constant_s);
  }
  // Written as an increment so that a steady input leaves the state bit-for-bit unchanged.
  ct_filtered_[i] += filter_gain_ * (ct - ct_filtered_[i]);
}

double DynamicWakeCoupling::emitted_ct(int j, double t_s) const {
  const auto& b = buffers_[j];
  // The buffer is in time order; before the run it holds the steady start.
  auto it =
      std::upper_bound(b.begin(), b.end(), t_s,
                       [](double t, const std::pair<double, double>& s) { return t < s.first; });
  if (it == b.begin()) return b.front().second;
  if (it == b.end()) return b.back().second;
  // Linear between the emitted samples around t.
  const auto& lo = *std::prev(it);
  const auto& hi = *it;
  return lo.second + (hi.second - lo.second) * (t_s - lo.first) / (hi.first - lo.first);
}

const std::vector<double>& DynamicWakeCoupling::update(double t_s,
                                                       const core::AmbientConditions& ambient) {
  const int n = model_.size();
  for (int j = 0; j < n; ++j) buffers_[j].emplace_back(t_s, ct_filtered_[j]);

  // Streamwise coordinate along the wind: the projection on the direction the wind blows to
  // (a rotation about any centre changes only a common offset, which the differences cancel).
  const double to_rad = 3.14159265358979323846 / 180.0;
  const double theta = (ambient.direction_deg - 270.0) * to_rad;
  const double c = std::cos(theta), s = std::sin(theta);
  std::vector<double> streamwise(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto& p = model_.turbines()[i];
    streamwise[i] = p.x_m * c - p.y_m * s;
  }
  if (!(ambient.wind_speed_m_s > 0)) {
    throw std::invalid_argument("DynamicWakeCoupling: ambient wind speed must be > 0");
  }
  const double u_c = settings_.advection_factor * ambient.wind_speed_m_s;
  double max_delay = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double dx = streamwise[i] - streamwise[j];
      const double tau = dx > 0 ? dx / u_c : 0.0;
      max_delay = std::max(max_delay, tau);
      ct_seen_(i, j) = tau > 0 ? emitted_ct(j, t_s - tau) : ct_filtered_[j];
    }
  }
  last_ = model_.evaluate(ambient, ct_seen_);
  for (int i = 0; i < n; ++i) {
    ratios_[i] = last_.rotor_wind_m_s[i] / model_.free_stream_rotor_wind_m_s(ambient, i);
  }
  // Drop samples older than any delay can reach: the farm's extent at the slowest convection
  // considered (3 m/s, below cut-in), so history survives a later drop of the wind.
  double extent = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) extent = std::max(extent, streamwise[i] - streamwise[j]);
  const double slowest = settings_.advection_factor * std::min(ambient.wind_speed_m_s, 3.0);
  const double horizon = t_s - std::max(max_delay, extent / slowest) - 2.0 * settings_.wake_step_s;
  for (auto& b : buffers_) {
    while (b.size() > 2 && b[1].first <= horizon) b.pop_front();
  }
  return ratios_;
}

}  // namespace farm::plant
