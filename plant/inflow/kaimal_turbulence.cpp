#include "plant/inflow/kaimal_turbulence.h"

#include "plant/inflow/turbulence_sampling.h"

#include <fftw3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <mutex>
#include <random>
#include <stdexcept>
#include <string>

namespace farm::plant {

namespace {

constexpr double kPi = 3.141592653589793238462643383279502884;
// IEC 61400-1 coherence: Coh = exp(-12 sqrt((f d/U)^2 + (0.12 d/L_c)^2)).
constexpr double kCoherenceDecay = 12.0;
constexpr double kCoherenceScaleFactor = 0.12;
// Above this kappa the asymptotic series of F is used (relative error < 1e-13 there).
constexpr double kAsymptoticKappa = 30.0;
// Composite 8-point Gauss-Legendre; 32 panels resolve exp(-2 kappa sin(phi)) to ~1e-13.
constexpr int kQuadraturePanels = 32;
constexpr double kGaussNodes[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                   0.9602898564975363};
constexpr double kGaussWeights[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                     0.1012285362903763};

// --- Portable elementary functions -----------------------------------------------------------
// glibc picks FMA or non-FMA builds of exp/pow/sin/cos at run time by CPU, and they may differ
// in the last bit; these use only + - * / and exact scaling, so every x86-64 machine agrees.

// 1/n, rounded once at compile time: the series multiply by it because a division in the inner
// loop costs ten times a multiplication.
constexpr std::array<double, 26> kInverse = [] {
  std::array<double, 26> a{};
  for (std::size_t n = 1; n < a.size(); ++n) a[n] = 1.0 / static_cast<double>(n);
  return a;
}();

}  // namespace

// exp(-y) for y >= 0: Cody-Waite reduction y = k ln2 + r, |r| <= ln2/2, Taylor to r^14
// (truncation < 1e-19 relative).
double portable_exp_neg(double y) {
  if (y > 700.0) return 0.0;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // fdlibm split: k * kLn2Hi is exact
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kInvLn2 = 1.44269504088896338700e+00;
  const int k = static_cast<int>(y * kInvLn2 + 0.5);
  const double r = (y - k * kLn2Hi) - k * kLn2Lo;
  double sum = 1.0;
  for (int n = 14; n >= 1; --n) sum = 1.0 - r * sum * kInverse[n];
  return std::ldexp(sum, -k);
}

// sin and cos on [0, pi/2] by Taylor series (truncation < 1e-20).
double portable_sin(double x) {
  const double x2 = x * x;
  double sum = 1.0;
  for (int n = 11; n >= 1; --n) sum = 1.0 - x2 * sum * kInverse[2 * n] * kInverse[2 * n + 1];
  return x * sum;
}
double portable_cos(double x) {
  const double x2 = x * x;
  double sum = 1.0;
  for (int n = 12; n >= 1; --n) sum = 1.0 - x2 * sum * kInverse[2 * n - 1] * kInverse[2 * n];
  return sum;
}

namespace {

// Cube root of y > 0 by Newton from a linear guess on the reduced mantissa; 7 steps reach the
// last bit from the guess's < 20 % error.
double portable_cbrt(double y) {
  int e = 0;
  double m = std::frexp(y, &e);  // y = m 2^e, m in [0.5, 1)
  int q = e / 3, r = e % 3;
  if (r < 0) {
    r += 3;
    q -= 1;
  }
  m = std::ldexp(m, r);  // in [0.5, 4)
  double c = 0.7 + 0.25 * m;
  for (int i = 0; i < 7; ++i) c = (2.0 * c + m / (c * c)) / 3.0;
  return std::ldexp(c, q);
}

// F(kappa) = int_0^2 exp(-kappa s) p(s) ds with s = 2 sin(phi), which makes the integrand
// analytic (p has a (2 - s)^(3/2) end point). With sn = sin(phi), cs = cos(phi):
//   F = (16/pi) int_0^(pi/2) sn cs (pi/2 - phi - sn cs) exp(-2 kappa sn) dphi.
double disk_average_exponential(double kappa) {
  if (kappa >= kAsymptoticKappa) {
    // Watson's lemma on p(s) = 2 s - (4/pi) s^2 + (4/pi)(s^4/24 + s^6/640 + s^8/7168 +
    // 5 s^10/294912 + ...).
    const double ik = 1.0 / kappa, ik2 = ik * ik;
    const double odd = ik2 * ik2 * ik * (1.0 + ik2 * (1.125 + ik2 * (5.625 + ik2 * 61.5234375)));
    return 2.0 * ik2 - (8.0 / kPi) * ik2 * ik + (4.0 / kPi) * odd;
  }
  // Beyond phi = 25/kappa the exponential is below e^-32 of its peak.
  const double phi_max = std::min(kPi / 2.0, 25.0 / std::max(kappa, 1e-300));
  const double half_width = 0.5 * phi_max / kQuadraturePanels;
  double sum = 0.0;
  for (int panel = 0; panel < kQuadraturePanels; ++panel) {
    const double mid = (2 * panel + 1) * half_width;
    for (int i = 0; i < 4; ++i) {
      for (const double sign : {-1.0, 1.0}) {
        const double phi = mid + sign * kGaussNodes[i] * half_width;
        const double s = portable_sin(phi), c = portable_cos(phi);
        sum += kGaussWeights[i] * s * c * (kPi / 2.0 - phi - s * c) *
               portable_exp_neg(2.0 * kappa * s);
      }
    }
  }
  return (16.0 / kPi) * sum * half_width;
}

void require(bool ok, const char* field, const std::string& expected, double got) {
  if (!ok) {
    throw std::invalid_argument(std::string("KaimalParameters.") + field + ": expected " +
                                expected + ", got " + std::to_string(got));
  }
}

void validate(const KaimalParameters& p) {
  auto finite_positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto finite_non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  require(finite_positive(p.mean_wind_m_s), "mean_wind_m_s", "a finite number > 0",
          p.mean_wind_m_s);
  require(finite_non_negative(p.turbulence_intensity), "turbulence_intensity",
          "a finite number >= 0", p.turbulence_intensity);
  require(finite_positive(p.length_scale_m), "length_scale_m", "a finite number > 0",
          p.length_scale_m);
  require(finite_non_negative(p.rotor_radius_m), "rotor_radius_m",
          "a finite number >= 0 (0 for the point series)", p.rotor_radius_m);
  require(finite_positive(p.duration_s), "duration_s", "a finite number > 0", p.duration_s);
  require(finite_positive(p.dt_s), "dt_s", "a finite number > 0", p.dt_s);
}

}  // namespace

// The FFTW planner (not fftw_execute) shares global state and is not thread-safe.
std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

namespace {}  // namespace

double kaimal_spectrum_m2_s(const KaimalParameters& p, double f_hz) {
  const double sigma_m_s = p.turbulence_intensity * p.mean_wind_m_s;
  const double l_over_u_s = p.length_scale_m / p.mean_wind_m_s;
  const double y = 1.0 + 6.0 * f_hz * l_over_u_s;
  const double c = portable_cbrt(y);
  return 4.0 * sigma_m_s * sigma_m_s * l_over_u_s / (y * c * c);
}

double rotor_averaging_filter(const KaimalParameters& p, double f_hz) {
  if (p.rotor_radius_m == 0.0) return 1.0;
  const double a = f_hz / p.mean_wind_m_s;
  const double b = kCoherenceScaleFactor / p.length_scale_m;
  const double decay_1_m = kCoherenceDecay * std::sqrt(a * a + b * b);
  return disk_average_exponential(decay_1_m * p.rotor_radius_m);
}

std::vector<double> rotor_effective_wind(const KaimalParameters& p) {
  validate(p);
  const std::size_t n = turbulence_sample_count(p.duration_s, p.dt_s, "KaimalParameters");
  std::size_t m = 2;
  while (m < n) m *= 2;
  const double df_hz = 1.0 / (static_cast<double>(m) * p.dt_s);

  std::unique_ptr<fftw_complex[], FftwFree> spec(fftw_alloc_complex(m / 2 + 1));
  std::unique_ptr<double[], FftwFree> x(fftw_alloc_real(m));
  if (!spec || !x) throw std::bad_alloc();
  fftw_plan plan = nullptr;
  {
    const std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    // ESTIMATE: the plan is a pure function of the size; NO_SIMD: no CPU-dependent codelets.
    plan = fftw_plan_dft_c2r_1d(static_cast<int>(m), spec.get(), x.get(),
                                FFTW_ESTIMATE | FFTW_NO_SIMD);
  }
  if (!plan) throw std::runtime_error("rotor_effective_wind: FFTW could not plan the transform");

  // c2r computes x_n = sum_k X_k e^{+2 pi i k n / M} over the full Hermitian spectrum, so
  // X_j = (A_j / 2) e^{i phi_j} gives A_j cos(2 pi j n / M + phi_j).
  std::mt19937_64 rng(p.seed);
  spec[0][0] = spec[0][1] = 0.0;
  for (std::size_t j = 1; j < m / 2; ++j) {
    const PhasePoint phase = draw_phase(rng);
    const double f_hz = static_cast<double>(j) * df_hz;
    const double s = kaimal_spectrum_m2_s(p, f_hz) * rotor_averaging_filter(p, f_hz);
    const double half_amplitude = std::sqrt(0.5 * s * df_hz) / phase.norm;
    spec[j][0] = half_amplitude * phase.cx;
    spec[j][1] = half_amplitude * phase.sy;
  }
  spec[m / 2][0] = spec[m / 2][1] = 0.0;

  fftw_execute(plan);
  {
    const std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    fftw_destroy_plan(plan);
  }

  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += x[i];
  const double mean = sum / static_cast<double>(n);
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = p.mean_wind_m_s + (x[i] - mean);
  return out;
}

farm::core::SignalPtr make_turbulent_wind(const KaimalParameters& p) {
  std::vector<double> values = rotor_effective_wind(p);
  std::vector<double> times_s(values.size());
  for (std::size_t k = 0; k < times_s.size(); ++k) times_s[k] = static_cast<double>(k) * p.dt_s;
  return farm::core::make_time_series(std::move(times_s), std::move(values),
                                      farm::core::Interpolation::kLinear);
}

}  // namespace farm::plant
