#pragma once
// Discrete low-pass filters of ROSCO (Filters.f90), discretised with the bilinear (Tustin) rule.
//
// SecondOrderLowPass:  H(s) = w^2 / (s^2 + 2 zeta w s + w^2)   (ROSCO SecLPFilter)
//   a2 y_k = b (x_k + 2 x_{k-1} + x_{k-2}) - a1 y_{k-1} - a0 y_{k-2},  b = dt^2 w^2,
//   a2 = b + 4 + 4 zeta w dt,  a1 = 2 b - 8,  a0 = b + 4 - 4 zeta w dt.
// FirstOrderLowPass:   H(s) = w / (s + w)                          (ROSCO LPFilter)
//   y_k = ((2 - w dt) y_{k-1} + w dt (x_k + x_{k-1})) / (2 + w dt).
// Both have unit DC gain; `reset(x)` puts them at rest at x.
#include <stdexcept>

namespace farm::control {

class SecondOrderLowPass {
 public:
  struct Parameters {
    double corner_frequency_rad_s;
    double damping_ratio;
    double dt_s;
  };
  struct State {
    double x1 = 0, x2 = 0, y1 = 0, y2 = 0;
  };

  explicit SecondOrderLowPass(const Parameters& p) {
    if (!(p.corner_frequency_rad_s > 0) || !(p.damping_ratio >= 0) || !(p.dt_s > 0)) {
      throw std::invalid_argument("SecondOrderLowPass: corner frequency and dt must be > 0");
    }
    const double b = p.dt_s * p.dt_s * p.corner_frequency_rad_s * p.corner_frequency_rad_s;
    const double d = 4.0 * p.damping_ratio * p.corner_frequency_rad_s * p.dt_s;
    inv_a2_ = 1.0 / (b + 4.0 + d);
    a1_ = 2.0 * b - 8.0;
    a0_ = b + 4.0 - d;
    b_ = b;
  }
  void reset(double x) { state_ = {x, x, x, x}; }
  double step(double x) {
    const double y =
        inv_a2_ * (b_ * (x + 2.0 * state_.x1 + state_.x2) - a1_ * state_.y1 - a0_ * state_.y2);
    state_ = {x, state_.x1, y, state_.y1};
    return y;
  }
  const State& state() const { return state_; }

 private:
  double inv_a2_ = 0, a1_ = 0, a0_ = 0, b_ = 0;
  State state_;
};

class FirstOrderLowPass {
 public:
  struct Parameters {
    double corner_frequency_rad_s;
    double dt_s;
  };
  explicit FirstOrderLowPass(const Parameters& p) : wdt_(p.corner_frequency_rad_s * p.dt_s) {
    if (!(p.corner_frequency_rad_s > 0) || !(p.dt_s > 0)) {
      throw std::invalid_argument("FirstOrderLowPass: corner frequency and dt must be > 0");
    }
  }
  void reset(double x) { x1_ = y1_ = x; }
  double step(double x) {
    const double y = ((2.0 - wdt_) * y1_ + wdt_ * (x + x1_)) / (2.0 + wdt_);
    x1_ = x;
    y1_ = y;
    return y;
  }
  double output() const { return y1_; }

 private:
  double wdt_;
  double x1_ = 0, y1_ = 0;
};

}  // namespace farm::control
