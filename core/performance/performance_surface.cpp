#include "core/performance/performance_surface.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace farm::core {

namespace {

// A grid counts as uniform if every node is within this fraction of a cell of lo + k * step:
// the O(1) guess is then at most one cell off, which locate() corrects with two comparisons.
constexpr double kUniformTolerance = 1e-6;

double sign(double v) {
  return static_cast<double>((v > 0.0) - (v < 0.0));
}

// Fritsch-Butland end slope (scipy's PchipInterpolator edge case): a 3-point one-sided estimate,
// limited so that it keeps the sign of the first secant and does not overshoot past 3 times it.
double pchip_end_slope(double h0, double h1, double m0, double m1) {
  double d = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1);
  if (sign(d) != sign(m0)) {
    d = 0.0;
  } else if (sign(m0) != sign(m1) && std::abs(d) > 3.0 * std::abs(m0)) {
    d = 3.0 * m0;
  }
  return d;
}

// PCHIP node slopes of y(x): the weighted harmonic mean of the neighbouring secants, zero where
// they differ in sign (a local extremum of the data), so each cell's cubic stays within the data's
// monotone trend instead of ringing.
std::vector<double> pchip_slopes(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  std::vector<double> h(n - 1);
  std::vector<double> m(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    h[k] = x[k + 1] - x[k];
    m[k] = (y[k + 1] - y[k]) / h[k];
  }
  std::vector<double> d(n);
  if (n == 2) {
    d[0] = d[1] = m[0];
    return d;
  }
  for (std::size_t k = 1; k + 1 < n; ++k) {
    if (m[k - 1] * m[k] <= 0.0) {
      d[k] = 0.0;
    } else {
      const double w1 = 2.0 * h[k] + h[k - 1];
      const double w2 = h[k] + 2.0 * h[k - 1];
      d[k] = (w1 + w2) / (w1 / m[k - 1] + w2 / m[k]);
    }
  }
  d[0] = pchip_end_slope(h[0], h[1], m[0], m[1]);
  d[n - 1] = pchip_end_slope(h[n - 2], h[n - 3], m[n - 2], m[n - 3]);
  return d;
}

// PCHIP slopes of every row (along the pitch axis) or every column (along the TSR axis) of f.
Eigen::MatrixXd slopes_along_pitch(const Eigen::MatrixXd& f, const std::vector<double>& pitch) {
  Eigen::MatrixXd out(f.rows(), f.cols());
  std::vector<double> y(static_cast<std::size_t>(f.cols()));
  for (Eigen::Index i = 0; i < f.rows(); ++i) {
    for (Eigen::Index j = 0; j < f.cols(); ++j) y[static_cast<std::size_t>(j)] = f(i, j);
    const std::vector<double> d = pchip_slopes(pitch, y);
    for (Eigen::Index j = 0; j < f.cols(); ++j) out(i, j) = d[static_cast<std::size_t>(j)];
  }
  return out;
}

Eigen::MatrixXd slopes_along_tsr(const Eigen::MatrixXd& f, const std::vector<double>& tsr) {
  Eigen::MatrixXd out(f.rows(), f.cols());
  std::vector<double> y(static_cast<std::size_t>(f.rows()));
  for (Eigen::Index j = 0; j < f.cols(); ++j) {
    for (Eigen::Index i = 0; i < f.rows(); ++i) y[static_cast<std::size_t>(i)] = f(i, j);
    const std::vector<double> d = pchip_slopes(tsr, y);
    for (Eigen::Index i = 0; i < f.rows(); ++i) out(i, j) = d[static_cast<std::size_t>(i)];
  }
  return out;
}

}  // namespace

PerformanceSurface::Axis PerformanceSurface::make_axis(const std::vector<double>& nodes) {
  Axis a;
  a.x = nodes;
  const int n = a.n();
  a.lo = nodes.front();
  a.hi = nodes.back();
  a.inv_h.resize(nodes.size());
  for (int c = 0; c + 1 < n; ++c) a.inv_h[c] = 1.0 / (a.x[c + 1] - a.x[c]);
  a.inv_h[n - 1] = -a.inv_h[n - 2];
  const double step = (a.hi - a.lo) / (n - 1);
  a.uniform = true;
  for (int k = 0; k < n; ++k) {
    if (std::abs(a.x[k] - (a.lo + k * step)) > kUniformTolerance * step) a.uniform = false;
  }
  a.inv_step = 1.0 / step;
  return a;
}

int PerformanceSurface::Axis::locate(double v) const {
  const int last = n() - 1;
  if (!uniform) {
    return static_cast<int>(std::upper_bound(x.begin(), x.end(), v) - x.begin()) - 1;
  }
  // v >= lo, so the truncation is a floor.
  int c = std::min(static_cast<int>((v - lo) * inv_step), last);
  if (c < last && v >= x[c + 1]) {
    ++c;
  } else if (v < x[c]) {
    --c;
  }
  return c;
}

PerformanceSurface::Cells PerformanceSurface::build_cells(const Eigen::MatrixXd& f) const {
  const Eigen::MatrixXd fx = slopes_along_pitch(f, table_.pitch_rad);
  const Eigen::MatrixXd fy = slopes_along_tsr(f, table_.tsr);
  // PCHIP is not linear, so the two orders differ; their mean treats the axes alike.
  const Eigen::MatrixXd fxy =
      0.5 * (slopes_along_tsr(fx, table_.tsr) + slopes_along_pitch(fy, table_.pitch_rad));

  Eigen::Matrix4d m;
  m << 1, 0, 0, 0,    //
      0, 0, 1, 0,     //
      -3, 3, -2, -1,  //
      2, -2, 1, 1;
  const int np = pitch_.n();
  const int nt = tsr_.n();
  Cells cells(static_cast<std::size_t>(np) * static_cast<std::size_t>(nt));
  for (int ci = 0; ci < nt; ++ci) {
    // The padded last cell runs from node n-1 back to n-2 (see Axis).
    const int ia = ci;
    const int ib = ci + 1 < nt ? ci + 1 : nt - 2;
    const double ht = tsr_.x[ib] - tsr_.x[ia];
    for (int cj = 0; cj < np; ++cj) {
      const int ja = cj;
      const int jb = cj + 1 < np ? cj + 1 : np - 2;
      const double hp = pitch_.x[jb] - pitch_.x[ja];
      // Rows: t-basis data (value at t=0, t=1, slope at t=0, t=1); columns: the same in u.
      Eigen::Matrix4d g;
      const std::array<int, 2> js{ja, jb};
      const std::array<int, 2> is{ia, ib};
      for (int p = 0; p < 2; ++p) {
        for (int q = 0; q < 2; ++q) {
          const int i = is[q];
          const int j = js[p];
          g(p, q) = f(i, j);
          g(p, q + 2) = fy(i, j) * ht;
          g(p + 2, q) = fx(i, j) * hp;
          g(p + 2, q + 2) = fxy(i, j) * hp * ht;
        }
      }
      const Eigen::Matrix4d a = m * g * m.transpose();
      Cell& cell = cells[static_cast<std::size_t>(ci) * np + cj];
      for (int k = 0; k < 4; ++k) {
        for (int l = 0; l < 4; ++l) cell.a[4 * k + l] = a(k, l);
      }
      // a_00 is the corner value; set it directly so node exactness does not rest on how the
      // product sums its zero terms.
      cell.a[0] = f(ia, ja);
    }
  }
  return cells;
}

PerformanceSurface::PerformanceSurface(PerformanceTable table) : table_(std::move(table)) {
  check_performance_table(table_);
  pitch_ = make_axis(table_.pitch_rad);
  tsr_ = make_axis(table_.tsr);
  cp_cells_ = build_cells(table_.cp);
  ct_cells_ = build_cells(table_.ct);
  cq_cells_ = build_cells(table_.cq);

  cp_max_ = {table_.cp(0, 0), table_.pitch_rad[0], table_.tsr[0]};
  for (Eigen::Index i = 0; i < table_.cp.rows(); ++i) {
    for (Eigen::Index j = 0; j < table_.cp.cols(); ++j) {
      if (table_.cp(i, j) > cp_max_.cp) {
        cp_max_ = {table_.cp(i, j), table_.pitch_rad[static_cast<std::size_t>(j)],
                   table_.tsr[static_cast<std::size_t>(i)]};
      }
    }
  }
}

template <bool kGradient>
SurfaceSample PerformanceSurface::evaluate(const Cells& cells, double pitch_rad, double tsr) const {
  if (std::isnan(pitch_rad) || std::isnan(tsr)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan, nan, false};
  }
  bool pitch_clamped = false;
  bool tsr_clamped = false;
  if (pitch_rad < pitch_.lo) {
    pitch_rad = pitch_.lo;
    pitch_clamped = true;
  } else if (pitch_rad > pitch_.hi) {
    pitch_rad = pitch_.hi;
    pitch_clamped = true;
  }
  if (tsr < tsr_.lo) {
    tsr = tsr_.lo;
    tsr_clamped = true;
  } else if (tsr > tsr_.hi) {
    tsr = tsr_.hi;
    tsr_clamped = true;
  }
  const int cj = pitch_.locate(pitch_rad);
  const int ci = tsr_.locate(tsr);
  const double t = (pitch_rad - pitch_.x[cj]) * pitch_.inv_h[cj];
  const double u = (tsr - tsr_.x[ci]) * tsr_.inv_h[ci];
  const double* a = cells[static_cast<std::size_t>(ci) * pitch_.x.size() + cj].a;

  // Horner in u for each power of t, then in t. At a node t = u = 0 and this returns a[0].
  double b[4];
  for (int k = 0; k < 4; ++k) {
    b[k] = ((a[4 * k + 3] * u + a[4 * k + 2]) * u + a[4 * k + 1]) * u + a[4 * k];
  }
  SurfaceSample s{};
  s.value = ((b[3] * t + b[2]) * t + b[1]) * t + b[0];
  s.inside = !pitch_clamped && !tsr_clamped;
  if constexpr (kGradient) {
    double db[4];
    for (int k = 0; k < 4; ++k) {
      db[k] = (3.0 * a[4 * k + 3] * u + 2.0 * a[4 * k + 2]) * u + a[4 * k + 1];
    }
    const double dv_dt = (3.0 * b[3] * t + 2.0 * b[2]) * t + b[1];
    const double dv_du = ((db[3] * t + db[2]) * t + db[1]) * t + db[0];
    s.d_dpitch_per_rad = pitch_clamped ? 0.0 : dv_dt * pitch_.inv_h[cj];
    s.d_dtsr = tsr_clamped ? 0.0 : dv_du * tsr_.inv_h[ci];
  }
  return s;
}

double PerformanceSurface::cp(double pitch_rad, double tsr) const {
  return evaluate<false>(cp_cells_, pitch_rad, tsr).value;
}
double PerformanceSurface::ct(double pitch_rad, double tsr) const {
  return evaluate<false>(ct_cells_, pitch_rad, tsr).value;
}
double PerformanceSurface::cq(double pitch_rad, double tsr) const {
  return evaluate<false>(cq_cells_, pitch_rad, tsr).value;
}
SurfaceSample PerformanceSurface::cp_sample(double pitch_rad, double tsr) const {
  return evaluate<true>(cp_cells_, pitch_rad, tsr);
}
SurfaceSample PerformanceSurface::ct_sample(double pitch_rad, double tsr) const {
  return evaluate<true>(ct_cells_, pitch_rad, tsr);
}
SurfaceSample PerformanceSurface::cq_sample(double pitch_rad, double tsr) const {
  return evaluate<true>(cq_cells_, pitch_rad, tsr);
}

bool PerformanceSurface::contains(double pitch_rad, double tsr) const {
  return pitch_rad >= pitch_.lo && pitch_rad <= pitch_.hi && tsr >= tsr_.lo && tsr <= tsr_.hi;
}

}  // namespace farm::core
