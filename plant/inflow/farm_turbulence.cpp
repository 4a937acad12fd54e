#include "plant/inflow/farm_turbulence.h"

#include "plant/inflow/turbulence_sampling.h"

#include <fftw3.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <mutex>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include "plant/inflow/kaimal_turbulence.h"

namespace farm::plant {

namespace {

constexpr double kPi = 3.141592653589793238462643383279502884;
// IEC 61400-1 coherence: Coh = exp(-a d sqrt((f/U)^2 + (0.12/L_c)^2)).
constexpr double kCoherenceScaleFactor = 0.12;
// Lines: turbines whose y' differ by less than this fraction of the smallest rotor diameter.
constexpr double kLineToleranceFraction = 0.01;
constexpr double kPointLineTolerance_m = 0.01;  // when every rotor radius is 0
// Diagonal jitter for a coherence matrix LLT cannot factor: first and largest value.
constexpr double kFirstJitter = 1e-12;
constexpr double kLargestJitter = 1e-6;

void require(bool ok, const char* field, const std::string& expected, double got) {
  if (!ok) {
    throw std::invalid_argument(std::string("FarmTurbulenceParameters.") + field + ": expected " +
                                expected + ", got " + std::to_string(got));
  }
}

void validate(const FarmTurbulenceParameters& p) {
  auto finite_positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto finite_non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  require(finite_positive(p.mean_wind_m_s), "mean_wind_m_s", "a finite number > 0",
          p.mean_wind_m_s);
  require(finite_non_negative(p.turbulence_intensity), "turbulence_intensity",
          "a finite number >= 0", p.turbulence_intensity);
  require(finite_positive(p.length_scale_m), "length_scale_m", "a finite number > 0",
          p.length_scale_m);
  require(std::isfinite(p.direction_deg), "direction_deg", "a finite number", p.direction_deg);
  require(!p.x_m.empty(), "x_m", "at least one turbine", 0.0);
  require(p.y_m.size() == p.x_m.size(), "y_m", "as many entries as x_m",
          static_cast<double>(p.y_m.size()));
  require(p.rotor_radius_m.size() == p.x_m.size(), "rotor_radius_m", "as many entries as x_m",
          static_cast<double>(p.rotor_radius_m.size()));
  for (std::size_t i = 0; i < p.x_m.size(); ++i) {
    require(std::isfinite(p.x_m[i]), "x_m", "finite numbers", p.x_m[i]);
    require(std::isfinite(p.y_m[i]), "y_m", "finite numbers", p.y_m[i]);
    require(finite_non_negative(p.rotor_radius_m[i]), "rotor_radius_m",
            "finite numbers >= 0 (0 for the point series)", p.rotor_radius_m[i]);
  }
  require(finite_positive(p.duration_s), "duration_s", "a finite number > 0", p.duration_s);
  require(finite_positive(p.dt_s), "dt_s", "a finite number > 0", p.dt_s);
  require(finite_positive(p.coherence_decay), "coherence_decay", "a finite number > 0",
          p.coherence_decay);
}

// cos and sin of theta = (wd - 270) mod 360 degrees: exact reduction to a quadrant and an angle
// in [0, 90) deg, then the portable series (exact 0 and 1 at the cardinal directions).
std::pair<double, double> wind_frame_cos_sin(double direction_deg) {
  double theta_deg = std::fmod(direction_deg - 270.0, 360.0);  // fmod is exact
  if (theta_deg < 0.0) theta_deg += 360.0;
  if (theta_deg >= 360.0) theta_deg = 0.0;
  const int quadrant = std::min(3, static_cast<int>(theta_deg / 90.0));
  const double r_rad = std::min(kPi / 2.0, (theta_deg - 90.0 * quadrant) * (kPi / 180.0));
  const double c = portable_cos(r_rad), s = portable_sin(r_rad);
  switch (quadrant) {
    case 0:
      return {c, s};
    case 1:
      return {-s, c};
    case 2:
      return {-c, -s};
    default:
      return {s, -c};
  }
}

struct WindFrame {
  std::vector<double> along_m;   // x', downwind
  std::vector<double> across_m;  // y'
};

// FLORIS's rotation about the centre of the bounding box (the centre is not added back: only
// differences of x' and y' are used).
WindFrame to_wind_frame(const FarmTurbulenceParameters& p) {
  const auto [xmin, xmax] = std::minmax_element(p.x_m.begin(), p.x_m.end());
  const auto [ymin, ymax] = std::minmax_element(p.y_m.begin(), p.y_m.end());
  const double xc = 0.5 * (*xmin + *xmax), yc = 0.5 * (*ymin + *ymax);
  const auto [cos_t, sin_t] = wind_frame_cos_sin(p.direction_deg);
  WindFrame w;
  w.along_m.resize(p.x_m.size());
  w.across_m.resize(p.x_m.size());
  for (std::size_t i = 0; i < p.x_m.size(); ++i) {
    const double dx = p.x_m[i] - xc, dy = p.y_m[i] - yc;
    w.along_m[i] = dx * cos_t - dy * sin_t;
    w.across_m[i] = dx * sin_t + dy * cos_t;
  }
  return w;
}

struct Line {
  std::vector<std::size_t> members;  // turbine indices, increasing
  double across_m = 0.0;             // mean y' of the members
  double rotor_radius_m = 0.0;       // of the first member in input order
};

std::vector<Line> lateral_lines(const std::vector<double>& across_m,
                                const std::vector<double>& rotor_radius_m) {
  double smallest_radius_m = 0.0;
  for (const double r : rotor_radius_m) {
    if (r > 0.0 && (smallest_radius_m == 0.0 || r < smallest_radius_m)) smallest_radius_m = r;
  }
  const double tolerance_m = smallest_radius_m > 0.0
                                 ? kLineToleranceFraction * 2.0 * smallest_radius_m
                                 : kPointLineTolerance_m;
  std::vector<std::size_t> order(across_m.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return across_m[a] < across_m[b]; });
  std::vector<Line> lines;
  double anchor_m = 0.0;
  for (const std::size_t i : order) {
    if (lines.empty() || !(across_m[i] - anchor_m < tolerance_m)) {
      lines.emplace_back();
      anchor_m = across_m[i];
    }
    lines.back().members.push_back(i);
  }
  for (Line& line : lines) {
    std::sort(line.members.begin(), line.members.end());
    double sum_m = 0.0;
    for (const std::size_t i : line.members) sum_m += across_m[i];
    line.across_m = sum_m / static_cast<double>(line.members.size());
    line.rotor_radius_m = rotor_radius_m[line.members.front()];
  }
  return lines;
}

// Lower Cholesky factor of the coherence matrix into `llt`, with a growing diagonal jitter only
// if the plain factorisation fails.
void factor_coherence(const Eigen::MatrixXd& coherence, Eigen::LLT<Eigen::MatrixXd>& llt) {
  llt.compute(coherence);
  for (double jitter = kFirstJitter; llt.info() != Eigen::Success; jitter *= 10.0) {
    if (jitter > kLargestJitter) {
      throw std::runtime_error(
          "farm_turbulence_series: the coherence matrix is not positive "
          "definite even with a diagonal jitter of 1e-6");
    }
    Eigen::MatrixXd jittered = coherence;
    jittered.diagonal().array() += jitter;
    llt.compute(jittered);
  }
}

// Veers synthesis of the line series v_k(n dt), n = 0..n_gen-1, each with its sample mean
// replaced by U.
std::vector<std::vector<double>> line_series(const FarmTurbulenceParameters& p,
                                             const std::vector<Line>& lines, std::size_t n_gen) {
  const std::size_t nl = lines.size();
  std::size_t m = 2;
  while (m < n_gen) m *= 2;
  const std::size_t bins = m / 2 + 1;
  const double df_hz = 1.0 / (static_cast<double>(m) * p.dt_s);

  // One KaimalParameters per distinct radius; line_filter[k] indexes it.
  std::vector<KaimalParameters> kaimal;
  std::vector<std::size_t> line_filter(nl);
  for (std::size_t k = 0; k < nl; ++k) {
    std::size_t u = 0;
    while (u < kaimal.size() && kaimal[u].rotor_radius_m != lines[k].rotor_radius_m) ++u;
    if (u == kaimal.size()) {
      KaimalParameters kp;
      kp.mean_wind_m_s = p.mean_wind_m_s;
      kp.turbulence_intensity = p.turbulence_intensity;
      kp.length_scale_m = p.length_scale_m;
      kp.rotor_radius_m = lines[k].rotor_radius_m;
      kp.duration_s = p.duration_s;
      kp.dt_s = p.dt_s;
      kp.seed = p.seed;
      kaimal.push_back(kp);
    }
    line_filter[k] = u;
  }

  // Fourier coefficients X_k(f_j), interleaved (re, im), line-major.
  std::vector<double> coeff(nl * bins * 2, 0.0);
  std::mt19937_64 rng(p.seed);
  std::vector<PhasePoint> phase(nl);
  std::vector<double> spectrum(kaimal.size()), amplitude(nl);
  Eigen::MatrixXd coherence =
      Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(nl), static_cast<Eigen::Index>(nl));
  Eigen::LLT<Eigen::MatrixXd> llt(static_cast<Eigen::Index>(nl));
  const double coherence_floor = kCoherenceScaleFactor / p.length_scale_m;
  for (std::size_t j = 1; j < m / 2; ++j) {
    for (std::size_t l = 0; l < nl; ++l) phase[l] = draw_phase(rng);
    const double f_hz = static_cast<double>(j) * df_hz;
    for (std::size_t u = 0; u < kaimal.size(); ++u) {
      spectrum[u] = kaimal_spectrum_m2_s(kaimal[u], f_hz) * rotor_averaging_filter(kaimal[u], f_hz);
    }
    for (std::size_t k = 0; k < nl; ++k) {
      amplitude[k] = std::sqrt(0.5 * spectrum[line_filter[k]] * df_hz);
    }
    if (nl > 1) {
      const double a = f_hz / p.mean_wind_m_s;
      const double decay_1_m =
          p.coherence_decay * std::sqrt(a * a + coherence_floor * coherence_floor);
      for (std::size_t k = 1; k < nl; ++k) {
        for (std::size_t l = 0; l < k; ++l) {
          const double d_m = std::abs(lines[k].across_m - lines[l].across_m);
          const double c = portable_exp_neg(decay_1_m * d_m);
          coherence(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(l)) = c;
          coherence(static_cast<Eigen::Index>(l), static_cast<Eigen::Index>(k)) = c;
        }
      }
      factor_coherence(coherence, llt);
    }
    for (std::size_t k = 0; k < nl; ++k) {
      double re = 0.0, im = 0.0;
      for (std::size_t l = 0; l <= k; ++l) {
        // G_kl; one line: G = [1] without a factorisation, and then t = amplitude / |disk point|
        // exactly as rotor_effective_wind computes its half amplitude.
        const double g =
            nl > 1 ? llt.matrixLLT()(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(l))
                   : 1.0;
        const double t = amplitude[k] * g / phase[l].norm;
        re += t * phase[l].cx;
        im += t * phase[l].sy;
      }
      coeff[(k * bins + j) * 2] = re;
      coeff[(k * bins + j) * 2 + 1] = im;
    }
  }

  std::unique_ptr<fftw_complex[], FftwFree> spec(fftw_alloc_complex(bins));
  std::unique_ptr<double[], FftwFree> x(fftw_alloc_real(m));
  if (!spec || !x) throw std::bad_alloc();
  fftw_plan plan = nullptr;
  {
    const std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    // ESTIMATE: the plan is a pure function of the size; NO_SIMD: no CPU-dependent codelets.
    plan = fftw_plan_dft_c2r_1d(static_cast<int>(m), spec.get(), x.get(),
                                FFTW_ESTIMATE | FFTW_NO_SIMD);
  }
  if (!plan) throw std::runtime_error("farm_turbulence_series: FFTW could not plan the transform");
  struct PlanGuard {
    fftw_plan plan;
    ~PlanGuard() {
      const std::lock_guard<std::mutex> lock(fftw_planner_mutex());
      fftw_destroy_plan(plan);
    }
  } guard{plan};

  std::vector<std::vector<double>> out(nl, std::vector<double>(n_gen));
  for (std::size_t k = 0; k < nl; ++k) {
    // c2r overwrites its input, so the spectrum is copied in for every line.
    for (std::size_t j = 0; j < bins; ++j) {
      spec[j][0] = coeff[(k * bins + j) * 2];
      spec[j][1] = coeff[(k * bins + j) * 2 + 1];
    }
    fftw_execute(plan);
    double sum = 0.0;
    for (std::size_t i = 0; i < n_gen; ++i) sum += x[i];
    const double mean = sum / static_cast<double>(n_gen);
    for (std::size_t i = 0; i < n_gen; ++i) out[k][i] = p.mean_wind_m_s + (x[i] - mean);
  }
  return out;
}

}  // namespace

std::vector<std::vector<double>> farm_turbulence_series(const FarmTurbulenceParameters& p) {
  validate(p);
  const std::size_t n = turbulence_sample_count(p.duration_s, p.dt_s, "FarmTurbulenceParameters");
  const WindFrame frame = to_wind_frame(p);
  const std::vector<Line> lines = lateral_lines(frame.across_m, p.rotor_radius_m);

  // Advection: turbine i reads its line at k + shift_i samples, shift_i = (x'_max - x'_i)/(U dt).
  const auto [along_min, along_max] =
      std::minmax_element(frame.along_m.begin(), frame.along_m.end());
  const double u_dt_m = p.mean_wind_m_s * p.dt_s;
  const double largest_shift = (*along_max - *along_min) / u_dt_m;
  require(largest_shift < static_cast<double>(kMaxTurbulenceSamples), "x_m",
          "a farm crossed by the mean wind in fewer than 2^24 steps of dt_s", largest_shift);
  const auto extra = static_cast<std::size_t>(std::ceil(largest_shift));
  const std::size_t n_gen = n + extra;
  require(n_gen <= kMaxTurbulenceSamples, "duration_s",
          "at most 2^24 samples per line including the advection delay",
          static_cast<double>(n_gen));

  const std::vector<std::vector<double>> v = line_series(p, lines, n_gen);
  std::vector<std::vector<double>> out(p.x_m.size(), std::vector<double>(n));
  for (std::size_t k = 0; k < lines.size(); ++k) {
    for (const std::size_t i : lines[k].members) {
      const double shift = (*along_max - frame.along_m[i]) / u_dt_m;  // <= largest_shift
      const double whole = std::floor(shift);
      const double frac = shift - whole;
      const auto offset = static_cast<std::size_t>(whole);
      for (std::size_t s = 0; s < n; ++s) {
        const std::size_t idx = s + offset;
        // frac = 0 reads the sample itself, bit for bit; idx + 1 < n_gen whenever frac > 0.
        out[i][s] = frac == 0.0 ? v[k][idx] : v[k][idx] + frac * (v[k][idx + 1] - v[k][idx]);
      }
    }
  }
  return out;
}

std::vector<farm::core::SignalPtr> make_farm_turbulence(const FarmTurbulenceParameters& p) {
  std::vector<std::vector<double>> series = farm_turbulence_series(p);
  std::vector<farm::core::SignalPtr> signals;
  signals.reserve(series.size());
  for (std::vector<double>& values : series) {
    std::vector<double> times_s(values.size());
    for (std::size_t k = 0; k < times_s.size(); ++k) {
      times_s[k] = static_cast<double>(k) * p.dt_s;
    }
    signals.push_back(farm::core::make_time_series(std::move(times_s), std::move(values),
                                                   farm::core::Interpolation::kLinear));
  }
  return signals;
}

}  // namespace farm::plant
