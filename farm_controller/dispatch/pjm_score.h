#pragma once
// PJM regulation performance score and the farm's power-tracking metrics, from sampled series.
//
// PJM performance score (PJM Manual 12 "Balancing Operations", sec. 4.4.6 / 4.5.6, as quoted and
// implemented in UMich pjmScoringPassFailv5.m; docs/models.md, "Farm controller"):
//   Both series are down-sampled to 10 s (every n-th sample, n = 10 s / sample period, which must
//   be an integer): Reg_j, Resp_j.
//   For each scoring instant j and each delay delta = 0, 10, ..., 300 s (d = delta / 10 s):
//     r_j(delta) = Pearson correlation of Reg[j .. j+30] and Resp[j+d .. j+d+30]  (5 min, 31
//     samples) D(delta)   = |(delta - 5 min) / 5 min| = (5 min - delta) / 5 min
//                  (with latency_allowance_s = L: (5 min - max(0, delta - L)) / 5 min; Manual 12
//                  sec. 4.5.6 allows 10 s of propagation latency; the default L = 0 is the formula)
//   "Correlation and Delay are determined together by finding the 10 second interval with the
//   highest coincident Correlation and Delay score" (Manual 12 sec. 4.4.6):
//     delta*_j = argmax_delta [ r_j(delta) + D(delta) ]   (smallest delta on ties)
//     accuracy A_j = clip(r_j(delta*_j), 0, 1),  delay D_j = D(delta*_j)
//   (DelaySelection::kMaxCorrelation instead takes delta*_j = argmax_delta r_j(delta).)
//   If the standard deviation of the Reg window is <= flat_threshold * mean|Reg|, Manual 12 sets
//   the correlation to 1 - |slope_Reg - slope_Resp| (linear regressions); the manual leaves the
//   slopes' units open: here each slope is the regression's rise over the 5 min window divided by
//   mean|Reg|. A Reg that varies against a flat Resp window has correlation 0.
//   Precision P = clip(1 - (1/n) sum_j |Resp_j - Reg_j| / mean_j |Reg_j|, 0, 1) over all n
//   10 s samples of the test ("hourly average regulation signal"; for a wind farm, Reg is the
//   absolute farm power demand).
//   Scoring instants: every j whose windows fit entirely in the test (j + 30 + 30 <= n - 1), so a
//   test needs at least 61 samples (600 s). A and D are the means over the instants, and the
//   composite score S = (A + D + P) / 3; PJM qualifies a resource at S >= 0.75.
// Invalid series (sizes differ, non-finite values, sample period not > 0) throw
// std::invalid_argument.
#include <optional>
#include <vector>

namespace farm::farmctl {

enum class DelaySelection {
  kMaxCorrelationPlusDelay,  // Manual 12
  kMaxCorrelation,
};

struct PjmParameters {
  double latency_allowance_s = 0;  // in [0, 300)
  double flat_threshold = 1e-9;    // relative to mean|Reg|
  DelaySelection selection = DelaySelection::kMaxCorrelationPlusDelay;
};

struct PjmScore {
  double accuracy = 0;
  double delay = 0;
  double precision = 0;
  double composite = 0;
  double mean_delay_s = 0;  // mean of delta* over the instants
  long instants = 0;
  bool passed = false;  // composite >= 0.75
};

// Interval of the scoring grid and the window, delay range (s).
inline constexpr double kPjmIntervalS = 10.0;
inline constexpr double kPjmWindowS = 300.0;

// Samples per 10 s interval for a sample period (s) that is finite and > 0: 10 s / period when
// that is a whole number (to 1e-9), else 0.
long samples_per_pjm_interval(double sample_period_s);

// The score of `response` against `regulation` (same length, sampled every sample_period_s), or
// nullopt when the test is too short for one scoring instant. Throws std::invalid_argument for
// invalid series, a sample period that does not divide 10 s, or a regulation signal that is zero
// everywhere (precision undefined).
std::optional<PjmScore> compute_pjm_score(const std::vector<double>& regulation,
                                          const std::vector<double>& response,
                                          double sample_period_s, const PjmParameters& p = {});

// The same score from series already on the 10 s grid (Reg_j, Resp_j above: what
// compute_pjm_score keeps of its inputs), for callers that down-sample as they go. Same errors.
std::optional<PjmScore> compute_pjm_score_on_grid(const std::vector<double>& regulation_10s,
                                                  const std::vector<double>& response_10s,
                                                  const PjmParameters& p = {});

}  // namespace farm::farmctl
