#pragma once
// Stability margins of a sampled loop, computed on its frequency response L(e^{j w dt}) as
// identified, not on a fitted model.
//
//   gain margin    GM = -20 log10 |L(w_180)| at every phase crossover arg L(w_180) = -180 deg
//                  (the smallest; +inf if the phase never reaches -180 deg in the band)
//   phase margin   PM = 180 deg + arg L(w_c) at every gain crossover |L(w_c)| = 1 (the smallest)
//   sensitivity    M_s = max_w |1 / (1 + L)|
// The phase is unwrapped from the lowest frequency up. Crossovers are located by linear
// interpolation between the grid points that bracket them; the grid must be fine and ascending.
//
// Thrust loop of the switching controller in thrust tracking, broken at P_dem (W):
//   L(z) = K(z) G_F(z) + c_v F_f(z) G_v(z)
//   K(z) = K_P + K_I dt / (1 - z^-1)               (the PI as implemented, W/N)
//   F_f(z) = alpha / (1 - (1 - alpha) z^-1)         (the feed-forward's filter)
//   c_v = -dP_ff/dv (W per m/s)                      (the feed-forward's slope at the point)
//   G_F, G_v: the responses of F_hat (N/W) and v_hat (m/s per W) to P_dem.
#include <complex>
#include <vector>

namespace farm::control {

struct SampledLoopMargins {
  double gain_margin_db = 0;
  double phase_crossover_rad_s = 0;  // where GM is taken (0 when GM is +inf)
  double phase_margin_deg = 0;
  double crossover_rad_s = 0;  // where PM is taken (0 if |L| never crosses 1)
  double sensitivity_peak = 0;
};

SampledLoopMargins sampled_loop_margins(const std::vector<double>& w_rad_s,
                                        const std::vector<std::complex<double>>& loop);

struct ThrustLoopGains {
  double kp_w_per_n = 0;
  double ki_w_per_n_s = 0;
  double feedforward_slope_w_per_m_s = 0;  // c_v = -dP_ff/dv >= 0 (0: no feed-forward)
  double feedforward_alpha = 1;            // 1 - exp(-w_f dt)
  double dt_s = 0;
};

// L(e^{j w dt}) of the thrust loop at each frequency, from the responses of F_hat and v_hat.
std::vector<std::complex<double>> thrust_loop_response(
    const std::vector<double>& w_rad_s, const std::vector<std::complex<double>>& thrust_n_per_w,
    const std::vector<std::complex<double>>& wind_m_s_per_w, const ThrustLoopGains& k);

}  // namespace farm::control
