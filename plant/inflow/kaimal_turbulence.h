#pragma once
// Reproducible rotor-effective turbulent wind speed: one time series per turbine whose spectrum
// is the IEC Kaimal point spectrum averaged over the rotor disk.
//
// Point spectrum (IEC 61400-1 Ed.3 Annex B, longitudinal component, one-sided, m^2/s^2 per Hz):
//   S_u(f) = 4 sigma^2 (L/U) / (1 + 6 f L/U)^(5/3),   sigma = TI * U,   L = 8.1 Lambda_1.
// Rotor average: the rotor-effective wind is the area average of u over the disk of radius R.
// With the IEC coherence between two points at distance d (Annex B, eq. B.3),
//   Coh(d, f) = exp(-d b(f)),   b(f) = 12 sqrt((f/U)^2 + (0.12/L_c)^2),   L_c = L,
// its spectrum is the coherence-weighted double area integral of the point spectrum (the
// rotor-effective spectrum of lidar-assisted control, e.g. Schlipf, Schlipf & Kuehn 2013,
// Wind Energy 16:1107):
//   S_rot(f) = S_u(f) F(b(f) R),   F(kappa) = (1/A^2) int_A int_A exp(-kappa |x1 - x2| / R) dA dA.
// Because the coherence is exponential in d, F is a one-dimensional Laplace transform of the
// distance distribution of two uniform points in a unit disk (disk line picking),
//   p(s) = (4 s / pi) [acos(s/2) - (s/2) sqrt(1 - s^2/4)],  s in [0, 2],
//   F(kappa) = int_0^2 exp(-kappa s) p(s) ds,
// evaluated without approximating the model: Gauss-Legendre quadrature for kappa < 30 and the
// asymptotic series 2/k^2 - 8/(pi k^3) + (4/pi)(1/k^5 + 1.125/k^7 + 5.625/k^9 + 61.5/k^11)
// above (Watson's lemma; both agree with a brute-force integral to 1e-12). F(0) = 1, F(kappa) ~
// 2/kappa^2 at high frequency. Note that the IEC coherence is below 1 even at f = 0 (the 0.12/L_c
// term), so the rotor average also removes some of the slowest variance, not only the fast eddies.
//
// Synthesis (spectral representation with random phases, Shinozuka & Deodatis 1991, as in
// TurbSim): with M = the smallest power of two >= the number of samples, df = 1/(M dt),
//   u(t_n) = U + sum_{j=1}^{M/2-1} sqrt(2 S_rot(j df) df) cos(2 pi j n / M + phi_j) - mean,
// phases phi_j uniform from std::mt19937_64(seed), one inverse real FFT (FFTW, c2r). The sample
// mean of the fluctuation over the returned samples is subtracted, so the mean of the returned
// series is U to rounding. The resolved variance is sum_j S_rot(j df) df, i.e. the spectrum
// integrated over [1/(M dt), 1/(2 dt)] (minus what the mean removal takes): a finite record
// cannot hold periods longer than itself, so even the point series (R = 0) has a std below
// TI * U: measured std / (TI U) = 0.95 for 10 min at 10 Hz, 0.98-0.99 for one hour (U = 11 m/s,
// TI = 0.1, mean of 20 seeds).
// The rotor-effective std is lower still, by the rotor average. For U = 11 m/s, TI = 0.1,
// L = 340.2 m, R = 89.2 m: std(rotor) / std(point) = sqrt(int S F df / int S df) = 0.624 for an
// infinite record; measured 0.60 for 10 min at 10 Hz and 0.62-0.63 for one hour. The 0.12/L_c
// term accounts for 0.05 of the reduction (without it the ratio would be 0.675).
//
// Determinism: the same parameters give bit-identical samples on any x86-64 machine with this
// toolchain. The spectrum, the filter and the phases use only IEEE-exact arithmetic (+ - * /,
// sqrt) and self-contained polynomials, never libm's exp/pow/sin/cos whose glibc variants are
// chosen by CPU features (FMA or not); the FFT is planned with FFTW_ESTIMATE | FFTW_NO_SIMD so the
// plan and the codelets do not depend on the CPU either.
#include <cstdint>
#include <limits>
#include <mutex>
#include <vector>

#include "core/signals/signal.h"

namespace farm::plant {

struct KaimalParameters {
  // NaN defaults make a forgotten field an error rather than a silent zero.
  double mean_wind_m_s = std::numeric_limits<double>::quiet_NaN();
  double turbulence_intensity = std::numeric_limits<double>::quiet_NaN();  // sigma_u = TI * mean
  // IEC 61400-1 Kaimal integral scale L_u = 8.1 * Lambda_1, Lambda_1 = 42 m above 60 m hub height;
  // also the coherence scale L_c.
  double length_scale_m = 340.2;
  // Radius of the rotor-averaging filter; 0 gives the point (unfiltered) series.
  double rotor_radius_m = std::numeric_limits<double>::quiet_NaN();
  double duration_s = std::numeric_limits<double>::quiet_NaN();
  double dt_s = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t seed = 0;
};

// One-sided Kaimal point spectrum S_u(f) [m^2/s^2 per Hz] for f >= 0.
double kaimal_spectrum_m2_s(const KaimalParameters& p, double f_hz);
// The rotor-averaging filter F(b(f) R) = S_rot(f) / S_u(f), in (0, 1]; exactly 1 for R = 0.
double rotor_averaging_filter(const KaimalParameters& p, double f_hz);

// Samples at t = k dt_s, k = 0..K with K = ceil(duration_s / dt_s) (a ratio within 1e-9 of an
// integer counts as that integer, so 600 s / 0.1 s gives K = 6000). Throws std::invalid_argument
// for a non-positive mean wind, length scale, duration or dt, a negative TI or radius, or more
// than 2^24 samples.
std::vector<double> rotor_effective_wind(const KaimalParameters& p);

// rotor_effective_wind as a signal: linear interpolation between samples, held constant
// before t = 0 and after the last sample.
farm::core::SignalPtr make_turbulent_wind(const KaimalParameters& p);

// Building blocks shared with the farm generator (plant/inflow/farm_turbulence.h), exposed as they
// are: the CPU-independent elementary functions the spectrum and the filter are built from, and
// the lock that every FFTW planner call in the process must hold.
// exp(-y) for y >= 0 with + - * / and exact scaling only (0 for y > 700).
double portable_exp_neg(double y);
// sin(x) and cos(x) for x in [0, pi/2] by Taylor series (truncation < 1e-20).
double portable_sin(double x);
double portable_cos(double x);
// The FFTW planner (not fftw_execute) shares global state and is not thread-safe: create and
// destroy plans only while holding this mutex.
std::mutex& fftw_planner_mutex();

}  // namespace farm::plant
