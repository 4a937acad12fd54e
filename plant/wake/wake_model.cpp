#include "plant/wake/wake_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "plant/wake/crespo_hernandez.h"
#include "plant/wake/empirical_gauss_deficit.h"
#include "plant/wake/gauss_deficit.h"
#include "plant/wake/jensen_deficit.h"
#include "plant/wake/rotor_grid.h"

// Implementation notes (the equations are in wake_model.h and the three model headers).
//
// FLORIS pushes each turbine's wake onto every rotor point of the farm in upstream order. With
// free-stream superposition the combined field at a rotor does not depend on the order the wakes
// are added in, so this file pulls instead: it visits the targets upstream first and, for each,
// sums the wakes of the turbines ahead of it. A turbine's own wake needs only its Ct and local
// TI, which are final once the turbine itself has been visited, so one pass solves the steady
// problem (FLORIS's sequential solver) and the same pass serves the delayed-Ct evaluation. The
// work is O(N^2) pair tests plus O(n^2) per interacting pair; only n and n^2 doubles of scratch
// per call, nothing allocated inside the loops.
//
// Rotor grids: on FLORIS's turbine_grid the n x n points are separable (the y and z offsets are
// one linspace), so the Gaussian deficits take 2n (empirical: 3n) exponentials per pair, not
// n^2; a cubature grid is a list of points with weights, evaluated point by point.

namespace farm::plant {
namespace {

constexpr double kCtMin = 0.0001;  // FLORIS clips every Ct to [0.0001, 0.9999]
constexpr double kCtMax = 0.9999;
// A Gaussian wake is skipped at a rotor whose nearest point has exponent
// dy^2/(2 sigma_y^2) + dz^2/(2 sigma_z^2) above this: exp(-27.6) = 1.0e-12, so what is skipped
// is below 1e-12 u_init at every point (FLORIS evaluates it; the difference is far below the
// digits anyone reads) and can never reach the 0.05 m/s overlap threshold of the added TI.
constexpr double kGaussNegligibleExponent = 27.6;

enum class VelocityModel { kGauss, kJensen, kEmpiricalGauss };
enum class Combination { kSosfs, kFls, kMax };
enum class TurbulenceModel { kCrespoHernandez, kWakeInducedMixing, kNone };

struct Models {
  VelocityModel velocity = VelocityModel::kGauss;
  Combination combination = Combination::kSosfs;
  TurbulenceModel turbulence = TurbulenceModel::kCrespoHernandez;
  wake::RotorGridType grid = wake::RotorGridType::kTurbineGrid;
};

Models parse_models(const core::WakeSettings& s) {
  Models m;
  if (s.velocity_model == "gauss") {
    m.velocity = VelocityModel::kGauss;
  } else if (s.velocity_model == "jensen") {
    m.velocity = VelocityModel::kJensen;
  } else if (s.velocity_model == "empirical_gauss") {
    m.velocity = VelocityModel::kEmpiricalGauss;
  } else {
    throw std::invalid_argument("WakeModel: unknown velocity_model '" + s.velocity_model +
                                "' (expected gauss, jensen or empirical_gauss)");
  }
  if (s.combination_model == "sosfs") {
    m.combination = Combination::kSosfs;
  } else if (s.combination_model == "fls") {
    m.combination = Combination::kFls;
  } else if (s.combination_model == "max") {
    m.combination = Combination::kMax;
  } else {
    throw std::invalid_argument("WakeModel: unknown combination_model '" + s.combination_model +
                                "' (expected sosfs, fls or max)");
  }
  if (s.turbulence_model == "crespo_hernandez") {
    m.turbulence = TurbulenceModel::kCrespoHernandez;
  } else if (s.turbulence_model == "wake_induced_mixing") {
    m.turbulence = TurbulenceModel::kWakeInducedMixing;
  } else if (s.turbulence_model == "none") {
    m.turbulence = TurbulenceModel::kNone;
  } else {
    throw std::invalid_argument("WakeModel: unknown turbulence_model '" + s.turbulence_model +
                                "' (expected crespo_hernandez, wake_induced_mixing or none)");
  }
  // FLORIS pairs them this way: its empirical solver reads the mixing model's parameters, and
  // the sequential solver calls an added-turbulence model.
  if ((m.velocity == VelocityModel::kEmpiricalGauss) !=
      (m.turbulence == TurbulenceModel::kWakeInducedMixing)) {
    throw std::invalid_argument(
        "WakeModel: velocity_model empirical_gauss goes with turbulence_model "
        "wake_induced_mixing, and wake_induced_mixing only with empirical_gauss (got " +
        s.velocity_model + " with " + s.turbulence_model + ")");
  }
  m.grid = wake::parse_rotor_grid(s.rotor_grid);
  if (m.velocity == VelocityModel::kEmpiricalGauss) {
    const auto& k = s.emg_wake_expansion_rates;
    if (k.empty() || k.size() != s.emg_breakpoints_d.size() + 1) {
      throw std::invalid_argument(
          "WakeModel: empirical_gauss needs one more wake expansion rate than breakpoints (got " +
          std::to_string(k.size()) + " rates and " + std::to_string(s.emg_breakpoints_d.size()) +
          " breakpoints)");
    }
    if (!(s.emg_sigma_0_d > 0.0) || !(s.emg_smoothing_length_d > 0.0)) {
      throw std::invalid_argument(
          "WakeModel: empirical_gauss sigma_0_D and smoothing_length_D must be > 0");
    }
  }
  return m;
}

double clip_ct(double ct) {
  return std::clamp(ct, kCtMin, kCtMax);
}

// Zero-yaw, zero-tilt actuator-disc induction (FLORIS's operation models at gamma = 0).
double axial_induction(double ct) {
  return 0.5 * (1.0 - std::sqrt(1.0 - ct));
}

// Rotor-point offsets in y and in z: numpy.linspace(-D/4, D/4, n) (FLORIS TurbineGrid with
// radius_ratio 0.5), the hub alone for n = 1.
void rotor_offsets(double diameter_m, int n, double* out) {
  if (n == 1) {
    out[0] = 0.0;
    return;
  }
  const double start = -0.25 * diameter_m;
  const double stop = 0.25 * diameter_m;
  const double step = (stop - start) / static_cast<double>(n - 1);
  for (int k = 0; k < n; ++k) out[k] = static_cast<double>(k) * step + start;
  out[n - 1] = stop;
}

// FLORIS "cubic-mean" rotor average: cube root of the mean cube over the rotor points.
double cubic_mean(const double* u, int count) {
  double sum = 0.0;
  for (int k = 0; k < count; ++k) sum += u[k] * u[k] * u[k];
  return std::cbrt(sum / static_cast<double>(count));
}

// Power-law shear u_init(z) = U (z / z_ref)^alpha; z_ref = the first turbine's hub height when
// the reference height is negative (FLORIS reference_wind_height: -1).
struct Inflow {
  double wind_speed_m_s = 0;
  double alpha = 0;
  double z_ref_m = 0;

  Inflow(const core::AmbientConditions& a, const std::vector<TurbinePlacement>& turbines)
      : wind_speed_m_s(a.wind_speed_m_s), alpha(a.shear_exponent) {
    if (!std::isfinite(a.wind_speed_m_s) || a.wind_speed_m_s < 0.0) {
      throw std::invalid_argument("WakeModel: wind speed must be finite and >= 0");
    }
    if (!std::isfinite(a.turbulence_intensity) || a.turbulence_intensity < 0.0) {
      throw std::invalid_argument("WakeModel: turbulence intensity must be finite and >= 0");
    }
    if (!std::isfinite(alpha)) throw std::invalid_argument("WakeModel: shear exponent not finite");
    z_ref_m = a.reference_height_m < 0.0 && !turbines.empty() ? turbines.front().hub_height_m
                                                              : a.reference_height_m;
    if (alpha != 0.0 && !(z_ref_m > 0.0)) {
      throw std::invalid_argument("WakeModel: the shear reference height must be > 0");
    }
  }

  double at(double z_m) const {
    // alpha = 0 is the uniform inflow exactly, whatever z (even a rotor point below ground).
    if (alpha == 0.0) return wind_speed_m_s;
    if (!(z_m > 0.0)) {
      throw std::invalid_argument("WakeModel: a rotor point is at or below the ground (z = " +
                                  std::to_string(z_m) + " m) with shear");
    }
    return wind_speed_m_s * std::pow(z_m / z_ref_m, alpha);
  }
};

// Cubature rotor average (FLORIS "simple-cubature"): sum_k w_k u_k.
double weighted_mean(const double* u, const double* w, int count) {
  double sum = 0.0;
  for (int k = 0; k < count; ++k) sum += w[k] * u[k];
  return sum;
}

// (sum_k w_k u_k^3)^(1/3): the power-effective wind of a cubature grid.
double weighted_cubic_mean(const double* u, const double* w, int count) {
  double sum = 0.0;
  for (int k = 0; k < count; ++k) sum += w[k] * u[k] * u[k] * u[k];
  return std::cbrt(sum);
}

// Rotor average of turbine t's free-stream inflow, with the same arithmetic as a wakeless target
// in Pass::run() (u = u_init - 0 at each point, summed in the same order), so an unwaked
// turbine's wind ratio is exactly 1.
double free_stream_average(const TurbinePlacement& t, int n, wake::RotorGridType grid,
                           const Inflow& inflow) {
  if (grid == wake::RotorGridType::kCubature) {
    const auto pts = wake::rotor_points(grid, n, t.rotor_diameter_m);
    std::vector<double> u, w;
    for (const auto& p : pts) {
      u.push_back(inflow.at(t.hub_height_m + p.dz_m) - 0.0);
      w.push_back(p.weight);
    }
    return weighted_mean(u.data(), w.data(), static_cast<int>(u.size()));
  }
  std::vector<double> off(static_cast<std::size_t>(n));
  rotor_offsets(t.rotor_diameter_m, n, off.data());
  std::vector<double> u(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
  for (int p = 0; p < n; ++p) {
    for (int q = 0; q < n; ++q) {
      u[static_cast<std::size_t>(p * n + q)] = inflow.at(t.hub_height_m + off[q]) - 0.0;
    }
  }
  return cubic_mean(u.data(), n * n);
}

// What one source turbine's wake needs, built for the Ct it was last asked for.
struct SourceState {
  double ct = std::numeric_limits<double>::quiet_NaN();  // NaN: not built yet
  double ti = 0;      // local TI, final once the turbine has been visited as a target
  double mixing = 0;  // wake-induced mixing, final once the turbine has been visited as a target
  wake::GaussSource gauss;
  wake::JensenSource jensen;
  wake::EmpiricalGaussSource empirical;
  double axial_induction = 0;
  // constant a^ai I0^initial, computed when first needed (NaN until then): most pairs never
  // reach a rotor within Crespo's 2 D x 15 D box, and evaluate() rebuilds a source per pair.
  double crespo_factor = std::numeric_limits<double>::quiet_NaN();
};

// One evaluation (one ambient condition) of the farm.
class Pass {
 public:
  Pass(const std::vector<TurbinePlacement>& turbines, const core::WakeSettings& settings,
       const core::AmbientConditions& ambient)
      : turbines_(turbines),
        settings_(settings),
        models_(parse_models(settings)),
        inflow_(ambient, turbines),
        ambient_ti_(ambient.turbulence_intensity),
        ambient_ti_pow_initial_(std::pow(ambient.turbulence_intensity, settings.ch_initial)),
        n_(settings.rotor_points),
        points_(settings.rotor_points * settings.rotor_points),
        cubature_(models_.grid == wake::RotorGridType::kCubature),
        gauss_{settings.gauss_alpha, settings.gauss_beta, settings.gauss_ka, settings.gauss_kb},
        crespo_{settings.ch_constant, settings.ch_ai, settings.ch_initial, settings.ch_downstream},
        empirical_{settings.emg_wake_expansion_rates,
                   settings.emg_breakpoints_d,
                   settings.emg_sigma_0_d,
                   settings.emg_smoothing_length_d,
                   settings.emg_mixing_gain_velocity,
                   settings.emg_horizontal_deflection_gain_d,
                   settings.emg_vertical_deflection_gain_d,
                   settings.emg_deflection_rate,
                   settings.emg_mixing_gain_deflection,
                   settings.wim_atmospheric_ti_gain} {
    const std::size_t count = turbines.size();
    rotate(ambient.direction_deg);
    if (cubature_) {
      // Points of every rotor, their weights (the same for every rotor) and u_init per point.
      const std::size_t pc = static_cast<std::size_t>(points_);
      point_dy_.resize(count * pc);
      point_dz_.resize(count * pc);
      point_u_init_.resize(count * pc);
      half_width_.resize(count);
      for (std::size_t t = 0; t < count; ++t) {
        const auto pts = wake::rotor_points(models_.grid, n_, turbines[t].rotor_diameter_m);
        if (t == 0) {
          weights_.clear();
          for (const auto& p : pts) weights_.push_back(p.weight);
        }
        double hw = 0.0;
        for (std::size_t k = 0; k < pc; ++k) {
          point_dy_[t * pc + k] = pts[k].dy_m;
          point_dz_[t * pc + k] = pts[k].dz_m;
          point_u_init_[t * pc + k] = inflow_.at(turbines[t].hub_height_m + pts[k].dz_m);
          hw = std::max({hw, std::abs(pts[k].dy_m), std::abs(pts[k].dz_m)});
        }
        half_width_[t] = hw;
      }
    }
    // Rotor points and the free-stream inflow at their heights: per turbine, n values each
    // (the y and z offsets are the same linspace; u_init depends on z only).
    offsets_.resize(count * static_cast<std::size_t>(n_));
    u_init_.resize(count * static_cast<std::size_t>(n_));
    half_width_.resize(count);
    for (std::size_t t = 0; t < count && !cubature_; ++t) {
      double* off = &offsets_[t * static_cast<std::size_t>(n_)];
      rotor_offsets(turbines[t].rotor_diameter_m, n_, off);
      half_width_[t] = n_ == 1 ? 0.0 : -off[0];
      for (int q = 0; q < n_; ++q) {
        u_init_[t * static_cast<std::size_t>(n_) + static_cast<std::size_t>(q)] =
            inflow_.at(turbines[t].hub_height_m + off[q]);
      }
    }
    sources_.resize(count);
    wake_.resize(static_cast<std::size_t>(points_));
    deficit_.resize(static_cast<std::size_t>(points_));
    u_.resize(static_cast<std::size_t>(points_));
    ey_.resize(static_cast<std::size_t>(n_));
    ez_.resize(static_cast<std::size_t>(n_));
  }

  // source_ct(i, j): the clipped Ct of source j as target i sees it. solved(i, U_i): called once
  // turbine i's rotor wind is known, before any turbine downstream of it is visited.
  template <class SourceCt, class Solved>
  WakeSolution run(SourceCt source_ct, Solved solved) {
    const int count = static_cast<int>(turbines_.size());
    WakeSolution out;
    out.rotor_wind_m_s.assign(static_cast<std::size_t>(count), 0.0);
    out.turbulence_intensity.assign(static_cast<std::size_t>(count), ambient_ti_);
    out.wake_induced_mixing.assign(static_cast<std::size_t>(count), 0.0);
    out.power_wind_m_s.assign(static_cast<std::size_t>(count), 0.0);
    for (int k = 0; k < count; ++k) {
      const int i = order_[static_cast<std::size_t>(k)];
      const double ti = visit(i, k, source_ct);
      sources_[static_cast<std::size_t>(i)].ti = ti;
      out.turbulence_intensity[static_cast<std::size_t>(i)] = ti;
      out.wake_induced_mixing[static_cast<std::size_t>(i)] =
          sources_[static_cast<std::size_t>(i)].mixing;
      const double u_rotor = cubature_ ? weighted_mean(u_.data(), weights_.data(), points_)
                                       : cubic_mean(u_.data(), points_);
      out.power_wind_m_s[static_cast<std::size_t>(i)] =
          cubature_ ? weighted_cubic_mean(u_.data(), weights_.data(), points_) : u_rotor;
      out.rotor_wind_m_s[static_cast<std::size_t>(i)] = u_rotor;
      solved(i, u_rotor);
    }
    out.order = order_;
    out.streamwise_m = x_;
    out.spanwise_m = y_;
    return out;
  }

 private:
  // FLORIS rotate_coordinates_rel_west: theta = (wd - 270) mod 360 about the bounding-box
  // centre, then sort upstream first (ties by index, so the order is reproducible).
  void rotate(double direction_deg) {
    const std::size_t count = turbines_.size();
    x_.resize(count);
    y_.resize(count);
    order_.resize(count);
    if (count == 0) return;
    double x_min = turbines_[0].x_m, x_max = x_min, y_min = turbines_[0].y_m, y_max = y_min;
    for (const auto& t : turbines_) {
      x_min = std::min(x_min, t.x_m);
      x_max = std::max(x_max, t.x_m);
      y_min = std::min(y_min, t.y_m);
      y_max = std::max(y_max, t.y_m);
    }
    const double x_c = (x_min + x_max) / 2.0;
    const double y_c = (y_min + y_max) / 2.0;
    double theta_deg = std::fmod(direction_deg - 270.0, 360.0);
    if (theta_deg < 0.0) theta_deg += 360.0;
    const double theta_rad = theta_deg * (std::numbers::pi / 180.0);
    const double c = std::cos(theta_rad);
    const double s = std::sin(theta_rad);
    for (std::size_t t = 0; t < count; ++t) {
      const double dx = turbines_[t].x_m - x_c;
      const double dy = turbines_[t].y_m - y_c;
      x_[t] = dx * c - dy * s + x_c;
      y_[t] = dx * s + dy * c + y_c;
      order_[t] = static_cast<int>(t);
    }
    std::sort(order_.begin(), order_.end(), [this](int a, int b) {
      const double xa = x_[static_cast<std::size_t>(a)], xb = x_[static_cast<std::size_t>(b)];
      return xa < xb || (xa == xb && a < b);
    });
  }

  void build_source(int j, double ct) {
    SourceState& s = sources_[static_cast<std::size_t>(j)];
    const TurbinePlacement& t = turbines_[static_cast<std::size_t>(j)];
    const double x = x_[static_cast<std::size_t>(j)], y = y_[static_cast<std::size_t>(j)];
    const double a = axial_induction(ct);
    s.ct = ct;
    if (models_.velocity == VelocityModel::kGauss) {
      s.gauss = wake::make_gauss_source(x, y, t.hub_height_m, t.rotor_diameter_m, ct, s.ti, gauss_);
    } else if (models_.velocity == VelocityModel::kEmpiricalGauss) {
      const auto& tilts = settings_.rotor_tilt_deg;
      const double tilt_deg =
          static_cast<std::size_t>(j) < tilts.size() ? tilts[static_cast<std::size_t>(j)] : 0.0;
      s.empirical = wake::make_empirical_gauss_source(x, y, t.hub_height_m, t.rotor_diameter_m, ct,
                                                      tilt_deg * (std::numbers::pi / 180.0),
                                                      s.mixing, empirical_);
    } else {
      s.jensen = wake::make_jensen_source(x, y, t.hub_height_m, t.rotor_diameter_m, a,
                                          settings_.jensen_we);
    }
    s.axial_induction = a;
    s.crespo_factor = std::numeric_limits<double>::quiet_NaN();
  }

  // Gaussian wake of source s at target i's rotor points into deficit_ (m/s); false if it is
  // nil (or negligible, see kGaussNegligibleExponent) at every point.
  bool gauss_deficits(const SourceState& s, int i) {
    const wake::GaussSource& g = s.gauss;
    const std::size_t ti = static_cast<std::size_t>(i);
    double sigma = 0;
    if (!wake::gauss_sigma(g, x_[ti], &sigma)) return false;
    const double dy = y_[ti] - g.y_m;
    const double dz = turbines_[ti].hub_height_m - g.hub_height_m;
    const double dy_near = std::max(0.0, std::abs(dy) - half_width_[ti]);
    const double dz_near = std::max(0.0, std::abs(dz) - half_width_[ti]);
    const double inv_two_var = 1.0 / (2.0 * sigma * sigma);
    if ((dy_near * dy_near + dz_near * dz_near) * inv_two_var > kGaussNegligibleExponent) {
      return false;
    }
    const double amplitude = wake::gauss_amplitude(g, sigma, sigma);
    if (cubature_) {
      const std::size_t base = ti * static_cast<std::size_t>(points_);
      for (int k = 0; k < points_; ++k) {
        const std::size_t m = base + static_cast<std::size_t>(k);
        const double ey = dy + point_dy_[m];
        const double ez = dz + point_dz_[m];
        deficit_[static_cast<std::size_t>(k)] =
            amplitude * std::exp(-(ey * ey + ez * ez) * inv_two_var) * point_u_init_[m];
      }
      return true;
    }
    const double* off = &offsets_[ti * static_cast<std::size_t>(n_)];
    const double* u0 = &u_init_[ti * static_cast<std::size_t>(n_)];
    // Separable at zero veer: exp(-ry - rz) = exp(-ry) exp(-rz), 2n exponentials, not n^2.
    for (int p = 0; p < n_; ++p) {
      const double e = dy + off[p];
      ey_[static_cast<std::size_t>(p)] = std::exp(-e * e * inv_two_var);
    }
    for (int q = 0; q < n_; ++q) {
      const double e = dz + off[q];
      ez_[static_cast<std::size_t>(q)] = amplitude * std::exp(-e * e * inv_two_var) * u0[q];
    }
    for (int p = 0; p < n_; ++p) {
      for (int q = 0; q < n_; ++q) {
        deficit_[static_cast<std::size_t>(p * n_ + q)] =
            ey_[static_cast<std::size_t>(p)] * ez_[static_cast<std::size_t>(q)];
      }
    }
    return true;
  }

  // Jensen top-hat wake of source s at target i's rotor points into deficit_ (m/s).
  bool jensen_deficits(const SourceState& s, int i) {
    const wake::JensenSource& j = s.jensen;
    const std::size_t ti = static_cast<std::size_t>(i);
    const double dx = x_[ti] - j.x_m;
    if (!(dx > wake::kJensenEpsilon_m)) return false;
    const double radius = wake::jensen_cone_radius_m(j, dx);
    const double dy = y_[ti] - j.y_m;
    const double dz = turbines_[ti].hub_height_m - j.hub_height_m;
    const double dy_near = std::max(0.0, std::abs(dy) - half_width_[ti]);
    const double dz_near = std::max(0.0, std::abs(dz) - half_width_[ti]);
    if (dy_near * dy_near + dz_near * dz_near >= radius * radius) return false;
    const double d = wake::jensen_inside_deficit(j, dx);
    if (cubature_) {
      bool any = false;
      const std::size_t base = ti * static_cast<std::size_t>(points_);
      for (int k = 0; k < points_; ++k) {
        const std::size_t m = base + static_cast<std::size_t>(k);
        const double ey = dy + point_dy_[m];
        const double ez = dz + point_dz_[m];
        const bool inside = std::sqrt(ey * ey + ez * ez) < radius;
        any = any || inside;
        deficit_[static_cast<std::size_t>(k)] = inside ? d * point_u_init_[m] : 0.0;
      }
      return any;
    }
    const double* off = &offsets_[ti * static_cast<std::size_t>(n_)];
    const double* u0 = &u_init_[ti * static_cast<std::size_t>(n_)];
    bool any = false;
    for (int p = 0; p < n_; ++p) {
      const double ey = dy + off[p];
      for (int q = 0; q < n_; ++q) {
        const double ez = dz + off[q];
        // sqrt as FLORIS writes it, so a point exactly on the cone edge falls the same way.
        const bool inside = std::sqrt(ey * ey + ez * ez) < radius;
        any = any || inside;
        deficit_[static_cast<std::size_t>(p * n_ + q)] = inside ? d * u0[q] : 0.0;
      }
    }
    return any;
  }

  // Empirical Gaussian wake (with its ground mirror) of source s at target i's rotor points into
  // deficit_ (m/s); false if it is nil or negligible at every point.
  bool empirical_deficits(const SourceState& s, int i) {
    const wake::EmpiricalGaussSource& g = s.empirical;
    const std::size_t ti = static_cast<std::size_t>(i);
    wake::EmpiricalGaussSection sec;
    if (!wake::empirical_gauss_section(g, empirical_, x_[ti] - g.x_m, &sec)) return false;
    const double dy = y_[ti] - g.y_m;
    const double hub = turbines_[ti].hub_height_m;
    const double dz_real = hub - g.hub_height_m - sec.delta_z_m;  // from the wake centre
    const double dz_mirror = hub + g.hub_height_m - sec.delta_z_m;
    const double inv_y = 1.0 / (2.0 * sec.sigma_y_m * sec.sigma_y_m);
    const double inv_z = 1.0 / (2.0 * sec.sigma_z_m * sec.sigma_z_m);
    const double hw = half_width_[ti];
    const double ny = std::max(0.0, std::abs(dy) - hw);
    const double nz =
        std::min(std::max(0.0, std::abs(dz_real) - hw), std::max(0.0, std::abs(dz_mirror) - hw));
    if (ny * ny * inv_y + nz * nz * inv_z > wake::kEmpiricalNegligibleExponent) return false;
    const double c = sec.amplitude;
    if (cubature_) {
      const std::size_t base = ti * static_cast<std::size_t>(points_);
      for (int k = 0; k < points_; ++k) {
        const std::size_t m = base + static_cast<std::size_t>(k);
        const double ey = dy + point_dy_[m];
        const double er = dz_real + point_dz_[m];
        const double em = dz_mirror + point_dz_[m];
        const double fy = std::exp(-ey * ey * inv_y);
        const double fr = std::exp(-er * er * inv_z);
        const double fm = std::exp(-em * em * inv_z);
        deficit_[static_cast<std::size_t>(k)] =
            c * fy * std::sqrt(fr * fr + fm * fm) * point_u_init_[m];
      }
      return true;
    }
    const double* off = &offsets_[ti * static_cast<std::size_t>(n_)];
    const double* u0 = &u_init_[ti * static_cast<std::size_t>(n_)];
    // sqrt((C fy fr)^2 + (C fy fm)^2) = C fy sqrt(fr^2 + fm^2): 3n exponentials.
    for (int p = 0; p < n_; ++p) {
      const double e = dy + off[p];
      ey_[static_cast<std::size_t>(p)] = std::exp(-e * e * inv_y);
    }
    for (int q = 0; q < n_; ++q) {
      const double er = dz_real + off[q];
      const double em = dz_mirror + off[q];
      const double fr = std::exp(-er * er * inv_z);
      const double fm = std::exp(-em * em * inv_z);
      ez_[static_cast<std::size_t>(q)] = c * std::sqrt(fr * fr + fm * fm) * u0[q];
    }
    for (int p = 0; p < n_; ++p) {
      for (int q = 0; q < n_; ++q) {
        deficit_[static_cast<std::size_t>(p * n_ + q)] =
            ey_[static_cast<std::size_t>(p)] * ez_[static_cast<std::size_t>(q)];
      }
    }
    return true;
  }

  // Sums the wakes of the turbines ahead of target i (position k in the order) at its rotor
  // points, leaves u = u_init - W in u_, and returns its local TI.
  template <class SourceCt>
  double visit(int i, int k, SourceCt& source_ct) {
    const std::size_t ti = static_cast<std::size_t>(i);
    std::fill(wake_.begin(), wake_.end(), 0.0);
    double local_ti = ambient_ti_;
    double mixing_sq = 0.0;  // sum of the squared mixing contributions
    const double inv_points = 1.0 / static_cast<double>(points_);
    for (int kk = 0; kk < k; ++kk) {
      const int j = order_[static_cast<std::size_t>(kk)];
      const std::size_t tj = static_cast<std::size_t>(j);
      const double dx = x_[ti] - x_[tj];
      // Neither model has a deficit this close (Gauss: 0.1 m, Jensen: 0.001 m), nor Crespo.
      if (!(dx > wake::kJensenEpsilon_m)) continue;
      const double ct = source_ct(i, j);
      if (sources_[tj].ct != ct) build_source(j, ct);
      SourceState& s = sources_[tj];
      const bool any = models_.velocity == VelocityModel::kGauss    ? gauss_deficits(s, i)
                       : models_.velocity == VelocityModel::kJensen ? jensen_deficits(s, i)
                                                                    : empirical_deficits(s, i);
      if (!any) continue;
      int overlap = 0;
      for (int p = 0; p < points_; ++p) {
        const double w = deficit_[static_cast<std::size_t>(p)];
        double& acc = wake_[static_cast<std::size_t>(p)];
        overlap += w > wake::kOverlapDeficit_m_s ? 1 : 0;
        switch (models_.combination) {
          case Combination::kSosfs:
            acc += w * w;  // W^2; the square root is taken once at the end
            break;
          case Combination::kFls:
            acc += w;
            break;
          case Combination::kMax:
            acc = std::max(acc, w);
            break;
        }
      }
      if (models_.turbulence == TurbulenceModel::kCrespoHernandez && overlap > 0) {
        const double diameter = turbines_[tj].rotor_diameter_m;
        if (wake::crespo_in_reach(dx, y_[ti] - y_[tj], diameter)) {
          if (std::isnan(s.crespo_factor)) {
            s.crespo_factor =
                wake::crespo_source_factor(crespo_, s.axial_induction, ambient_ti_pow_initial_);
          }
          const double added = static_cast<double>(overlap) * inv_points *
                               wake::crespo_added_ti(crespo_, s.crespo_factor, dx, diameter);
          local_ti = std::max(local_ti, std::sqrt(added * added + ambient_ti_ * ambient_ti_));
        }
      }
      if (models_.turbulence == TurbulenceModel::kWakeInducedMixing && overlap > 0) {
        const double m =
            wake::mixing_contribution(static_cast<double>(overlap) * inv_points, s.axial_induction,
                                      dx, turbines_[ti].rotor_diameter_m);
        mixing_sq += m * m;
      }
    }
    if (models_.turbulence == TurbulenceModel::kWakeInducedMixing) {
      const double own = empirical_.atmospheric_ti_gain * ambient_ti_;
      sources_[ti].mixing = std::sqrt(own * own + mixing_sq);
    }
    const bool squares = models_.combination == Combination::kSosfs;
    if (cubature_) {
      const std::size_t base = ti * static_cast<std::size_t>(points_);
      for (int k = 0; k < points_; ++k) {
        const std::size_t m = static_cast<std::size_t>(k);
        u_[m] = point_u_init_[base + m] - (squares ? std::sqrt(wake_[m]) : wake_[m]);
      }
      return local_ti;
    }
    const double* u0 = &u_init_[ti * static_cast<std::size_t>(n_)];
    for (int p = 0; p < n_; ++p) {
      for (int q = 0; q < n_; ++q) {
        const std::size_t m = static_cast<std::size_t>(p * n_ + q);
        u_[m] = u0[q] - (squares ? std::sqrt(wake_[m]) : wake_[m]);
      }
    }
    return local_ti;
  }

  const std::vector<TurbinePlacement>& turbines_;
  const core::WakeSettings& settings_;
  Models models_;
  Inflow inflow_;
  double ambient_ti_;
  double ambient_ti_pow_initial_;  // I0^initial of Crespo-Hernandez, the same for every source
  int n_;
  int points_;
  bool cubature_;
  wake::GaussCoefficients gauss_;
  wake::CrespoCoefficients crespo_;
  wake::EmpiricalGaussCoefficients empirical_;
  // cubature grid: per turbine, points_ offsets and free-stream winds; one set of weights
  std::vector<double> point_dy_, point_dz_, point_u_init_, weights_;
  std::vector<double> x_, y_;  // wind frame, input order
  std::vector<int> order_;
  std::vector<double> offsets_, u_init_, half_width_;
  std::vector<SourceState> sources_;
  std::vector<double> wake_, deficit_, u_, ey_, ez_;  // scratch for the current target
};

}  // namespace

WakeModel::WakeModel(std::vector<TurbinePlacement> turbines, core::WakeSettings settings)
    : turbines_(std::move(turbines)), settings_(std::move(settings)) {
  const Models models = parse_models(settings_);  // throws on an unknown name
  if (settings_.rotor_points < 1) {
    throw std::invalid_argument("WakeModel: rotor_points must be >= 1, got " +
                                std::to_string(settings_.rotor_points));
  }
  if (models.grid == wake::RotorGridType::kCubature &&
      settings_.rotor_points > wake::kMaxCubaturePoints) {
    throw std::invalid_argument("WakeModel: turbine_cubature_grid takes 1 to " +
                                std::to_string(wake::kMaxCubaturePoints) + " points, got " +
                                std::to_string(settings_.rotor_points));
  }
  for (std::size_t t = 0; t < turbines_.size(); ++t) {
    const TurbinePlacement& p = turbines_[t];
    if (!(p.rotor_diameter_m > 0.0) || !std::isfinite(p.rotor_diameter_m)) {
      throw std::invalid_argument("WakeModel: turbine " + std::to_string(t) +
                                  " has a non-positive rotor diameter");
    }
    if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m) || !std::isfinite(p.hub_height_m)) {
      throw std::invalid_argument("WakeModel: turbine " + std::to_string(t) +
                                  " has a non-finite position or hub height");
    }
  }
}

WakeSolution WakeModel::evaluate(const core::AmbientConditions& ambient,
                                 const Eigen::MatrixXd& ct_seen) const {
  const Eigen::Index count = static_cast<Eigen::Index>(turbines_.size());
  if (ct_seen.rows() != count || ct_seen.cols() != count) {
    throw std::invalid_argument(
        "WakeModel::evaluate: ct_seen must be N x N (N = " + std::to_string(count) + ")");
  }
  Pass pass(turbines_, settings_, ambient);
  return pass.run([&ct_seen](int i, int j) { return clip_ct(ct_seen(i, j)); }, [](int, double) {});
}

WakeSolution WakeModel::evaluate_steady(
    const core::AmbientConditions& ambient,
    const std::function<double(int turbine, double rotor_wind_m_s)>& ct) const {
  Pass pass(turbines_, settings_, ambient);
  std::vector<double> ct_steady(turbines_.size(), kCtMin);
  return pass.run([&ct_steady](int, int j) { return ct_steady[static_cast<std::size_t>(j)]; },
                  [&ct_steady, &ct](int i, double u_rotor) {
                    ct_steady[static_cast<std::size_t>(i)] = clip_ct(ct(i, u_rotor));
                  });
}

double WakeModel::free_stream_rotor_wind_m_s(const core::AmbientConditions& ambient, int i) const {
  if (i < 0 || i >= size()) {
    throw std::out_of_range("WakeModel::free_stream_rotor_wind_m_s: no turbine " +
                            std::to_string(i));
  }
  const Inflow inflow(ambient, turbines_);
  return free_stream_average(turbines_[static_cast<std::size_t>(i)], settings_.rotor_points,
                             wake::parse_rotor_grid(settings_.rotor_grid), inflow);
}

}  // namespace farm::plant
