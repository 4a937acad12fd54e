#include "turbine_agent/control/loop_margins.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace farm::control {

SampledLoopMargins sampled_loop_margins(const std::vector<double>& w,
                                        const std::vector<std::complex<double>>& l) {
  if (w.size() != l.size() || w.size() < 2) {
    throw std::invalid_argument("sampled_loop_margins: need matching grids of >= 2 points");
  }
  const double deg = 180.0 / std::numbers::pi;
  std::vector<double> phase(l.size()), mag(l.size());
  for (std::size_t i = 0; i < l.size(); ++i) {
    mag[i] = std::abs(l[i]);
    double p = std::arg(l[i]) * deg;
    if (i > 0) {
      while (p - phase[i - 1] > 180.0) p -= 360.0;
      while (p - phase[i - 1] < -180.0) p += 360.0;
    }
    phase[i] = p;
  }
  SampledLoopMargins m;
  m.gain_margin_db = std::numeric_limits<double>::infinity();
  m.phase_margin_deg = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < l.size(); ++i) {
    m.sensitivity_peak = std::max(m.sensitivity_peak, 1.0 / std::abs(1.0 + l[i]));
    if (i == 0) continue;
    // Phase crossings of -180 deg (and of -180 - 360 n, for a loop that wraps further).
    for (double target = -180.0; target > -180.0 - 360.0 * 4; target -= 360.0) {
      const double a = phase[i - 1] - target, b = phase[i] - target;
      if ((a > 0) != (b > 0)) {
        const double f = a / (a - b);
        const double lm = std::exp((1 - f) * std::log(mag[i - 1]) + f * std::log(mag[i]));
        const double gm = -20.0 * std::log10(lm);
        if (gm < m.gain_margin_db) {
          m.gain_margin_db = gm;
          m.phase_crossover_rad_s = w[i - 1] + f * (w[i] - w[i - 1]);
        }
      }
    }
    const double a = std::log(mag[i - 1]), b = std::log(mag[i]);
    if ((a > 0) != (b > 0)) {
      const double f = a / (a - b);
      const double pm = 180.0 + (1 - f) * phase[i - 1] + f * phase[i];
      if (pm < m.phase_margin_deg) {
        m.phase_margin_deg = pm;
        m.crossover_rad_s = w[i - 1] + f * (w[i] - w[i - 1]);
      }
    }
  }
  return m;
}

std::vector<std::complex<double>> thrust_loop_response(const std::vector<double>& w,
                                                       const std::vector<std::complex<double>>& g_f,
                                                       const std::vector<std::complex<double>>& g_v,
                                                       const ThrustLoopGains& k) {
  if (g_f.size() != w.size() || g_v.size() != w.size()) {
    throw std::invalid_argument("thrust_loop_response: responses and grid differ in size");
  }
  std::vector<std::complex<double>> l(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    const std::complex<double> z_inv = std::polar(1.0, -w[i] * k.dt_s);
    const std::complex<double> pi = k.kp_w_per_n + k.ki_w_per_n_s * k.dt_s / (1.0 - z_inv);
    const std::complex<double> filter =
        k.feedforward_alpha / (1.0 - (1.0 - k.feedforward_alpha) * z_inv);
    l[i] = pi * g_f[i] + k.feedforward_slope_w_per_m_s * filter * g_v[i];
  }
  return l;
}

}  // namespace farm::control
