#pragma once
// Reproducible farm-wide turbulent inflow: one rotor-effective wind speed series per turbine,
// coherent between turbines side by side and advected with the mean wind from one turbine to the
// next (frozen turbulence). The single-turbine building blocks are those of
// plant/inflow/kaimal_turbulence.h (Kaimal spectrum, rotor-averaging filter, portable functions).
//
// 1. Wind frame. Positions are rotated about the centre of the layout's bounding box by
//    theta = (wd - 270) mod 360, wd the meteorological direction (where the wind comes from,
//    270 = from the west, blowing towards +x), as FLORIS does (floris.utilities.
//    rotate_coordinates_rel_west, FLORIS v4):
//      x' = dx cos(theta) - dy sin(theta),   y' = dx sin(theta) + dy cos(theta),
//    so that x' runs downwind and wd = 270 leaves the frame unchanged. cos and sin come from the
//    portable Taylor series (exact at multiples of 90 deg), not libm.
// 2. Lateral lines. Turbines sorted by y' are grouped greedily: a turbine joins the current line
//    if its y' is less than tol above the y' of the line's first (lowest) member,
//    tol = 1 % of the smallest non-zero rotor diameter (1 cm if every radius is 0). A line's
//    lateral position is the mean y' of its members; lines are numbered by increasing y'.
// 3. One series per line, Veers (1988, "Three-dimensional wind simulation", Sandia report
//    SAND88-0152). With M = the smallest power of two >= the generated samples, df = 1/(M dt),
//    at every f_j = j df, j = 1..M/2-1, the one-sided cross-spectral matrix of the lines is
//      S_kl(f) = sqrt(S_k(f) S_l(f)) Coh(|y'_k - y'_l|, f),
//      Coh(d, f) = exp(-a d sqrt((f/U)^2 + (0.12/L)^2))          (IEC 61400-1 Ed.3, eq. B.3),
//    with S_k(f) = S_u(f) F_k(f) the Kaimal point spectrum times the rotor-averaging filter of the
//    line's first turbine in input order (kaimal_spectrum_m2_s and rotor_averaging_filter; a line
//    of turbines with different radii uses that one radius for all). Since S = D Coh D with
//    D = diag(sqrt(S_k)), its Cholesky factor is H = D G with G the Cholesky factor (Eigen LLT) of
//    the coherence matrix, which has a unit diagonal and stays factorable where an S_k is 0 or
//    tiny (a diagonal jitter from 1e-12, times 10 up to 1e-6, is added only if LLT fails). With
//    independent unit phasors e^{i phi_l} (phi uniform, std::mt19937_64(seed), all lines' phases
//    of f_1, then of f_2, ...) the line's Fourier coefficient is
//      X_k(f_j) = sqrt(S_k(f_j) df / 2) sum_{l<=k} G_kl(f_j) e^{i phi_l(f_j)},
//    so that E|X_k|^2 = S_k df / 2 and E[X_k conj(X_l)] = S_kl df / 2; one inverse real FFT per
//    line (FFTW c2r) gives v_k(n dt) = sum_j 2 Re(X_k(f_j) e^{2 pi i j n / M}). X(0) = X(M/2) = 0.
//    Each line's sample mean over its generated samples is removed and U added, as
//    rotor_effective_wind does. A single turbine (one line, G = [1]) therefore gives exactly the
//    series of rotor_effective_wind with the same parameters and seed, bit for bit.
// 4. Advection (Taylor's frozen turbulence, Taylor 1938): the wind at x' is the wind at the most
//    upstream turbine's plane x'_min delayed by tau = (x' - x'_min) / U. Each line is generated on
//    [0, T + tau_max] (tau_max = (x'_max - x'_min) / U) and turbine i reads its line at
//      u_i(k dt) = v(k dt + tau_max - tau_i),
//    linearly interpolated between line samples, so the most downstream turbine reads v at the
//    sample times and each turbine sees what a turbine upstream of it on its line saw
//    (x'_down - x'_up)/U earlier.
//
// Approximations, stated: the lines are correlated through the point coherence of their hub
// centres although their spectra are rotor-averaged; the rotor-averaging filter keeps the IEC
// decay 12 of kaimal_turbulence.h whatever coherence_decay says; the turbulence is frozen, so
// turbines on one line see exactly the same eddies (no decay of streamwise coherence with
// distance); only the longitudinal component at hub height; no wake-added turbulence.
//
// Determinism: as kaimal_turbulence.h, only + - * / and sqrt, the portable exp/sin/cos, raw
// std::mt19937_64 draws converted by hand, Eigen LLT, and FFTW planned with
// FFTW_ESTIMATE | FFTW_NO_SIMD under fftw_planner_mutex(): the same parameters give bit-identical
// series on any x86-64 machine with this toolchain.
#include <cstdint>
#include <limits>
#include <vector>

#include "core/signals/signal.h"

namespace farm::plant {

struct FarmTurbulenceParameters {
  // NaN defaults make a forgotten field an error rather than a silent zero.
  double mean_wind_m_s = std::numeric_limits<double>::quiet_NaN();         // U
  double turbulence_intensity = std::numeric_limits<double>::quiet_NaN();  // sigma_u = TI * U
  double length_scale_m = 340.2;  // Kaimal L_u = 8.1 Lambda_1, also the coherence scale L_c
  // Meteorological: where the wind comes from (270 = wind from west, blowing towards +x).
  double direction_deg = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> x_m, y_m;        // turbine positions in the farm frame
  std::vector<double> rotor_radius_m;  // per turbine, for the rotor-averaging filter (0: point)
  double duration_s = std::numeric_limits<double>::quiet_NaN();
  double dt_s = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t seed = 0;
  double coherence_decay = 12.0;  // IEC 61400-1 exponential coherence constant a
};

// Rotor-effective turbulent wind at each turbine, coherent between turbines and advected with the
// mean wind: farm_turbulence_series as signals, linear interpolation between the samples, held
// constant before t = 0 and after the last sample (as make_turbulent_wind).
std::vector<farm::core::SignalPtr> make_farm_turbulence(const FarmTurbulenceParameters& p);

// The same as sampled series: one row per turbine in input order, samples at t = k dt_s for
// k = 0..K, K = ceil(duration_s / dt_s) (a ratio within 1e-9 of an integer counts as that
// integer, as in rotor_effective_wind). Throws std::invalid_argument for no turbines, position or
// radius vectors of unequal lengths, a non-finite position or direction, a negative or non-finite
// radius, a non-positive mean wind, length scale, duration, dt or coherence decay, a negative TI,
// or more than 2^24 generated samples per line; std::runtime_error if a coherence matrix cannot be
// factored even with the largest jitter (not seen for lines at distinct y'). Memory: the Fourier
// coefficients of all lines, 16 bytes x lines x (M/2 + 1).
std::vector<std::vector<double>> farm_turbulence_series(const FarmTurbulenceParameters& p);

}  // namespace farm::plant
