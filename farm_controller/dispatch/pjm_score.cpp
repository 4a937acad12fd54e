#include "farm_controller/dispatch/pjm_score.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace farm::farmctl {

namespace {

constexpr long kWindowIntervals = 30;  // 5 min of 10 s intervals (31 samples)
constexpr long kMaxDelayIntervals = 30;

void check_finite(const std::vector<double>& v, const char* what) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      throw std::invalid_argument(std::string(what) + ": sample " + std::to_string(i) +
                                  " is not finite");
    }
  }
}

void check_series(const std::vector<double>& regulation, const std::vector<double>& response) {
  if (regulation.size() != response.size()) {
    throw std::invalid_argument("compute_pjm_score: " + std::to_string(regulation.size()) +
                                " regulation samples but " + std::to_string(response.size()) +
                                " response samples");
  }
  check_finite(regulation, "compute_pjm_score: regulation");
  check_finite(response, "compute_pjm_score: response");
}

// Regression slope (per sample) of v[first .. first + count - 1] against the sample index.
double slope(const std::vector<double>& v, long first, long count) {
  const double mean_x = 0.5 * static_cast<double>(count - 1);
  double mean_y = 0;
  for (long i = 0; i < count; ++i) mean_y += v[static_cast<std::size_t>(first + i)];
  mean_y /= static_cast<double>(count);
  double sxy = 0, sxx = 0;
  for (long i = 0; i < count; ++i) {
    const double dx = static_cast<double>(i) - mean_x;
    sxy += dx * (v[static_cast<std::size_t>(first + i)] - mean_y);
    sxx += dx * dx;
  }
  return sxy / sxx;
}

// Correlation score of Reg[j..j+W] against Resp[j+d..j+d+W] per Manual 12 sec. 4.4.6.
double correlation(const std::vector<double>& reg, const std::vector<double>& resp, long j, long d,
                   double scale, double flat_threshold) {
  const long count = kWindowIntervals + 1;
  double mean_reg = 0, mean_resp = 0;
  for (long i = 0; i < count; ++i) {
    mean_reg += reg[static_cast<std::size_t>(j + i)];
    mean_resp += resp[static_cast<std::size_t>(j + d + i)];
  }
  mean_reg /= static_cast<double>(count);
  mean_resp /= static_cast<double>(count);
  double sxy = 0, sxx = 0, syy = 0;
  for (long i = 0; i < count; ++i) {
    const double x = reg[static_cast<std::size_t>(j + i)] - mean_reg;
    const double y = resp[static_cast<std::size_t>(j + d + i)] - mean_resp;
    sxy += x * y;
    sxx += x * x;
    syy += y * y;
  }
  const double std_reg = std::sqrt(sxx / static_cast<double>(count));
  if (std_reg <= flat_threshold * scale) {
    const double rise = static_cast<double>(kWindowIntervals) / scale;
    return 1.0 - std::abs(slope(reg, j, count) - slope(resp, j + d, count)) * rise;
  }
  if (!(syy > 0)) return 0.0;
  return sxy / std::sqrt(sxx * syy);
}

}  // namespace

long samples_per_pjm_interval(double sample_period_s) {
  const double ratio = kPjmIntervalS / sample_period_s;
  const long every = std::lround(ratio);
  return every >= 1 && std::abs(ratio - static_cast<double>(every)) <= 1e-9 * ratio ? every : 0;
}

std::optional<PjmScore> compute_pjm_score(const std::vector<double>& regulation,
                                          const std::vector<double>& response,
                                          double sample_period_s, const PjmParameters& p) {
  check_series(regulation, response);
  if (!std::isfinite(sample_period_s) || !(sample_period_s > 0)) {
    throw std::invalid_argument("compute_pjm_score: sample period must be > 0 s");
  }
  const long every = samples_per_pjm_interval(sample_period_s);
  if (every == 0) {
    throw std::invalid_argument("compute_pjm_score: the sample period must divide 10 s");
  }
  std::vector<double> reg, resp;
  for (std::size_t i = 0; i < regulation.size(); i += static_cast<std::size_t>(every)) {
    reg.push_back(regulation[i]);
    resp.push_back(response[i]);
  }
  return compute_pjm_score_on_grid(reg, resp, p);
}

std::optional<PjmScore> compute_pjm_score_on_grid(const std::vector<double>& reg,
                                                  const std::vector<double>& resp,
                                                  const PjmParameters& p) {
  check_series(reg, resp);
  if (!std::isfinite(p.latency_allowance_s) || p.latency_allowance_s < 0 ||
      p.latency_allowance_s >= kPjmWindowS || !std::isfinite(p.flat_threshold) ||
      p.flat_threshold < 0) {
    throw std::invalid_argument("compute_pjm_score: invalid parameters");
  }

  const long n = static_cast<long>(reg.size());
  double scale = 0;
  for (double v : reg) scale += std::abs(v);
  if (n > 0) scale /= static_cast<double>(n);
  if (n > 0 && !(scale > 0)) {
    throw std::invalid_argument("compute_pjm_score: the regulation signal is zero everywhere");
  }
  const long instants = n - kWindowIntervals - kMaxDelayIntervals;
  if (instants < 1) return std::nullopt;

  PjmScore s;
  s.instants = instants;
  double sum_a = 0, sum_d = 0, sum_delay_s = 0;
  for (long j = 0; j < instants; ++j) {
    double best = -std::numeric_limits<double>::infinity();
    double best_r = 0, best_d = 0, best_delay_s = 0;
    for (long d = 0; d <= kMaxDelayIntervals; ++d) {
      const double delay_s = static_cast<double>(d) * kPjmIntervalS;
      const double r = correlation(reg, resp, j, d, scale, p.flat_threshold);
      const double ds = std::clamp(
          (kPjmWindowS - std::max(0.0, delay_s - p.latency_allowance_s)) / kPjmWindowS, 0.0, 1.0);
      const double key = p.selection == DelaySelection::kMaxCorrelation ? r : r + ds;
      if (key > best) {
        best = key;
        best_r = r;
        best_d = ds;
        best_delay_s = delay_s;
      }
    }
    sum_a += std::clamp(best_r, 0.0, 1.0);
    sum_d += best_d;
    sum_delay_s += best_delay_s;
  }
  double abs_error = 0;
  for (long j = 0; j < n; ++j) {
    abs_error += std::abs(resp[static_cast<std::size_t>(j)] - reg[static_cast<std::size_t>(j)]);
  }
  const double m = static_cast<double>(instants);
  s.accuracy = sum_a / m;
  s.delay = sum_d / m;
  s.mean_delay_s = sum_delay_s / m;
  s.precision = std::clamp(1.0 - abs_error / static_cast<double>(n) / scale, 0.0, 1.0);
  s.composite = (s.accuracy + s.delay + s.precision) / 3.0;
  s.passed = s.composite >= 0.75;
  return s;
}

}  // namespace farm::farmctl
