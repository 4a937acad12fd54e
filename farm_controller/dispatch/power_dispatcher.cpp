#include "farm_controller/dispatch/power_dispatcher.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace farm::farmctl {

namespace {

double clip(double v, double lo, double hi) {
  return std::min(std::max(v, lo), hi);
}

}  // namespace

PowerDispatcher::PowerDispatcher(Parameters p) : p_(std::move(p)) {
  const std::string who = "PowerDispatcher: ";
  if (p_.rated_power_w.empty()) throw std::invalid_argument(who + "no turbines");
  for (std::size_t i = 0; i < p_.rated_power_w.size(); ++i) {
    const double r = p_.rated_power_w[i];
    if (!std::isfinite(r) || !(r > 0)) {
      throw std::invalid_argument(who + "rated power of turbine " + std::to_string(i) +
                                  " must be finite and > 0 W");
    }
  }
  if (std::isnan(p_.integral_time_s) || !(p_.integral_time_s > 0)) {
    throw std::invalid_argument(who + "integral_time_s must be > 0 (+inf: no integral action)");
  }
  if (!std::isfinite(p_.response_time_constant_s) || p_.response_time_constant_s < 0) {
    throw std::invalid_argument(who + "response_time_constant_s must be finite and >= 0");
  }
  if (!std::isfinite(p_.transfer_time_constant_s) || p_.transfer_time_constant_s < 0) {
    throw std::invalid_argument(who + "transfer_time_constant_s must be finite and >= 0");
  }
  if (p_.stale_after_steps < 0) throw std::invalid_argument(who + "stale_after_steps must be >= 0");
  if (!std::isfinite(p_.saturation_tolerance_fraction) || p_.saturation_tolerance_fraction < 0 ||
      p_.saturation_tolerance_fraction >= 1) {
    throw std::invalid_argument(who + "saturation_tolerance_fraction must be in [0, 1)");
  }
  if (!std::isfinite(p_.saturation_tolerance_w) || p_.saturation_tolerance_w < 0) {
    throw std::invalid_argument(who + "saturation_tolerance_w must be finite and >= 0");
  }
  if (!(p_.lost_power_fraction >= 0 && p_.lost_power_fraction <= 1)) {
    throw std::invalid_argument(who + "lost_power_fraction must be in [0, 1]");
  }
  const std::size_t n = p_.rated_power_w.size();
  state_.turbines.resize(n);
  for (Classes* c : {&now_, &old_}) {
    c->cls.resize(n);
    c->limited.resize(n);
    c->held.resize(n);
  }
  for (auto* v : {&share_, &target_, &allocated_, &redistributed_, &capability_, &old_share_,
                  &old_target_, &old_allocated_, &old_redistributed_, &old_capability_}) {
    v->resize(n);
  }
}

bool PowerDispatcher::status_valid(std::size_t i, const TurbineStatus& s) const {
  const double rated = p_.rated_power_w[i];
  return std::isfinite(s.power_w) && std::isfinite(s.available_power_w) &&
         s.available_power_w >= 0 && s.power_w >= -rated && s.power_w <= 2.0 * rated;
}

void PowerDispatcher::record(long step, int turbine, std::string what, double value) {
  events_.push_back({step, turbine, std::move(what), value});
}

std::vector<DispatchEvent> PowerDispatcher::take_events() {
  std::vector<DispatchEvent> out;
  out.swap(events_);
  return out;
}

void PowerDispatcher::set_references_in_force(const std::vector<double>& reference_w) {
  if (reference_w.size() != size() || state_.started) {
    throw std::invalid_argument(
        "PowerDispatcher::set_references_in_force: one reference per turbine, before the first "
        "step");
  }
  for (std::size_t i = 0; i < size(); ++i)
    state_.turbines[i].reference_w = clip(reference_w[i], 0.0, p_.rated_power_w[i]);
  state_.references_known = true;
}

bool PowerDispatcher::gives_headroom(Class c, bool limited, bool held) const {
  return c == Class::kNormal && !held && (p_.limited_turbines_take_over || !limited);
}

double PowerDispatcher::capability_of(std::size_t i, Class c) const {
  const double rated = p_.rated_power_w[i];
  const TurbineStatus& s = state_.turbines[i].last_valid;
  switch (c) {
    case Class::kLost:
      return state_.turbines[i].ever_valid
                 ? std::min(clip(s.power_w, 0.0, rated), p_.lost_power_fraction * rated)
                 : 0.0;
    case Class::kThrust:
      return clip(s.power_w, 0.0, rated);
    case Class::kNormal:
      break;
  }
  return clip(s.available_power_w, 0.0, rated);
}

PowerDispatcher::Allocation PowerDispatcher::allocate(double command_w, const Classes& c,
                                                      std::vector<double>& share,
                                                      std::vector<double>& target,
                                                      std::vector<double>& allocated,
                                                      std::vector<double>& redistributed,
                                                      std::vector<double>& capability) const {
  const std::size_t n = size();
  double weight_sum = 0;
  if (p_.split == Split::kProportional) {
    for (std::size_t i = 0; i < n; ++i) {
      const auto& t = state_.turbines[i];
      const double w =
          t.ever_valid ? clip(t.last_valid.available_power_w, 0.0, p_.rated_power_w[i]) : 0.0;
      share[i] = w;  // the weight, for now
      weight_sum += w;
    }
  }
  if (!(weight_sum > 0)) {  // equal split, or proportional with nothing available
    for (std::size_t i = 0; i < n; ++i) share[i] = 1.0;
    weight_sum = static_cast<double>(n);
  }
  Allocation a;
  double footroom_w = 0, held_w = 0;
  for (std::size_t i = 0; i < n; ++i) {
    share[i] = command_w * (share[i] / weight_sum);
    capability[i] = capability_of(i, c.cls[i]);
    if (c.cls[i] == Class::kLost) {
      a.deficit_w += share[i] - capability[i];  // signed; capability 0 unless f_lost > 0
    } else if (c.held[i]) {
      const double h = state_.turbines[i].held_reference_w;
      target[i] =
          clip(c.cls[i] == Class::kThrust ? h : std::max(h, share[i]), 0.0, p_.rated_power_w[i]);
      allocated[i] = std::min(target[i], capability[i]);
      a.deficit_w += share[i] - allocated[i];  // signed
      held_w += allocated[i];
    } else {
      a.deficit_w += std::max(0.0, share[i] - capability[i]);
      if (gives_headroom(c.cls[i], c.limited[i], false)) {
        a.headroom_w += std::max(0.0, capability[i] - share[i]);
        footroom_w += std::min(share[i], capability[i]);
      }
    }
  }
  double excess_w = 0;  // E: what the held turbines give beyond C even with the givers at 0
  if (p_.redistribution) {
    if (a.deficit_w >= 0) {
      a.redistributed_w = std::min(a.deficit_w, a.headroom_w);
    } else {
      a.redistributed_w = std::max(a.deficit_w, -footroom_w);
      excess_w = std::max(0.0, -a.deficit_w - footroom_w);
    }
  }
  const double held_scale = excess_w > 0 && held_w > 0 ? std::max(0.0, 1.0 - excess_w / held_w) : 1;
  for (std::size_t i = 0; i < n; ++i) {
    double x = 0;
    const bool giver = gives_headroom(c.cls[i], c.limited[i], c.held[i]);
    if (p_.redistribution && giver) {
      if (a.redistributed_w > 0 && a.headroom_w > 0) {
        x = a.redistributed_w * (std::max(0.0, capability[i] - share[i]) / a.headroom_w);
      } else if (a.redistributed_w < 0 && footroom_w > 0) {
        x = a.redistributed_w * (std::min(share[i], capability[i]) / footroom_w);
      }
    }
    redistributed[i] = x;
    if (c.cls[i] == Class::kLost) {
      target[i] = p_.redistribution ? capability[i] : share[i];
      allocated[i] = capability[i];
    } else if (c.held[i]) {
      if (held_scale < 1) target[i] = allocated[i] = allocated[i] * held_scale;
    } else if (giver && a.redistributed_w < 0) {
      target[i] = allocated[i] = std::max(0.0, std::min(share[i], capability[i]) + x);
    } else {
      target[i] = share[i] + x;
      allocated[i] = std::min(share[i], capability[i]) + x;
    }
  }
  return a;
}

PowerDispatcher::Availability PowerDispatcher::availability(
    long step, const std::vector<TurbineStatus>& statuses) const {
  if (statuses.size() != size()) {
    throw std::invalid_argument(
        "PowerDispatcher::availability: " + std::to_string(statuses.size()) + " statuses for " +
        std::to_string(size()) + " turbines");
  }
  Availability a;
  std::size_t active = 0;
  for (std::size_t i = 0; i < size(); ++i) {
    const TurbineStatus& s = statuses[i];
    if (!s.alive) continue;
    const TurbineState& t = state_.turbines[i];
    const TurbineStatus* use = status_valid(i, s) ? &s : (t.ever_valid ? &t.last_valid : nullptr);
    if (use == nullptr || step - use->step > p_.stale_after_steps) continue;
    a.available_power_w += clip(use->available_power_w, 0.0, p_.rated_power_w[i]);
    ++active;
  }
  a.all_reporting = active == size();
  return a;
}

void PowerDispatcher::check_inputs(const Inputs& in, double dt_s) const {
  const std::size_t n = size();
  if (!std::isfinite(dt_s) || !(dt_s > 0)) {
    throw std::invalid_argument("PowerDispatcher::step: dt must be finite and > 0 s");
  }
  if (in.turbines.size() != n) {
    throw std::invalid_argument("PowerDispatcher::step: " + std::to_string(in.turbines.size()) +
                                " statuses for " + std::to_string(n) + " turbines");
  }
  if (!in.thrust_limit_n.empty() && in.thrust_limit_n.size() != n) {
    throw std::invalid_argument(
        "PowerDispatcher::step: " + std::to_string(in.thrust_limit_n.size()) +
        " thrust limits for " + std::to_string(n) + " turbines");
  }
}

double PowerDispatcher::accept_demand(long k, double demand_w) {
  if (std::isfinite(demand_w) && demand_w >= 0) {
    state_.demand_w = demand_w;
  } else {
    ++state_.rejected_demands;
    record(k, -1, "farm demand must be finite and >= 0 W", demand_w);
  }
  return state_.demand_w;
}

void PowerDispatcher::classify(const Inputs& in, Step& st, Outputs& out) {
  const std::size_t n = size();
  const long k = st.k;
  const bool first = st.first;
  const bool hold = p_.redistribution && p_.hold_at_limit;
  for (std::size_t i = 0; i < n; ++i) {
    TurbineState& t = state_.turbines[i];
    const TurbineStatus& s = in.turbines[i];
    TurbineDispatch& o = out.turbines[i];
    if (s.alive) {
      if (status_valid(i, s)) {
        t.last_valid = s;
        t.ever_valid = true;
      } else {
        ++t.rejected_statuses;
        o.status_rejected = true;
        record(k, static_cast<int>(i),
               !std::isfinite(s.power_w) || !std::isfinite(s.available_power_w)
                   ? "status rejected: non-finite power or available power"
               : s.available_power_w < 0 ? "status rejected: negative available power"
                                         : "status rejected: power outside [-rated, 2 rated]",
               !std::isfinite(s.power_w) || s.available_power_w >= 0 ? s.power_w
                                                                     : s.available_power_w);
      }
    }
    if (!in.thrust_limit_n.empty()) {
      const double f = in.thrust_limit_n[i];
      if (!std::isnan(f) && f > 0) {
        t.thrust_limit_n = f;
      } else {
        ++t.rejected_thrust_limits;
        record(k, static_cast<int>(i), "thrust limit rejected: must be > 0 N (+inf for none)", f);
      }
    }
    const bool lost = !t.ever_valid || !s.alive || k - t.last_valid.step > p_.stale_after_steps;
    const double c_normal = capability_of(i, Class::kNormal);
    const double tol =
        std::max(p_.saturation_tolerance_w, p_.saturation_tolerance_fraction * c_normal);
    now_.cls[i] = lost                                                ? Class::kLost
                  : t.last_valid.mode == TurbineMode::kThrustTracking ? Class::kThrust
                                                                      : Class::kNormal;
    now_.limited[i] = std::isfinite(t.thrust_limit_n);
    // Held from the first step it reports thrust tracking under a limit, while the limit stays
    // and it is not lost; q_i is the reference in force then (its power when none applies).
    bool held = false;
    if (hold && !lost && now_.limited[i]) {
      if (!first && t.held && t.cls != Class::kLost) {
        held = true;
      } else if (now_.cls[i] == Class::kThrust) {
        held = true;
        const bool fresh = first ? !state_.references_known : t.cls == Class::kLost;
        t.held_reference_w =
            clip(fresh ? t.last_valid.power_w : t.reference_w, 0.0, p_.rated_power_w[i]);
      }
    }
    now_.held[i] = held;
    old_.cls[i] = first ? now_.cls[i] : t.cls;
    old_.limited[i] = first ? now_.limited[i] : t.limited;
    old_.held[i] = first ? now_.held[i] : t.held;
    if (now_.cls[i] != old_.cls[i] || now_.limited[i] != old_.limited[i] ||
        now_.held[i] != old_.held[i]) {
      st.event = true;
    }
    if (!lost) {
      ++st.active;
      o.thrust_limited = now_.cls[i] == Class::kThrust;
      o.saturated = o.thrust_limited || t.last_valid.power_w >= c_normal - tol;
      if (o.saturated) ++st.saturated;
    }
    o.lost = lost;
    o.thrust_limit_n = t.thrust_limit_n;
    o.limited = now_.limited[i];
    o.held = held;
  }
}

bool PowerDispatcher::returning(std::size_t i, bool first) const {
  return !first && old_.cls[i] == Class::kLost && now_.cls[i] != Class::kLost;
}

void PowerDispatcher::measure(const Inputs& in, Step& st) {
  double sum_power_w = 0;
  for (std::size_t i = 0; i < size(); ++i) {
    st.capability_w += capability_of(i, now_.cls[i]);
    sum_power_w += now_.cls[i] == Class::kLost ? capability_of(i, Class::kLost)
                                               : state_.turbines[i].last_valid.power_w;
  }
  st.farm_power_w = sum_power_w;
  if (in.metered_farm_power_w.has_value()) {
    if (std::isfinite(*in.metered_farm_power_w)) {
      st.farm_power_w = *in.metered_farm_power_w;
    } else {
      record(st.k, -1, "metered farm power rejected: not finite", *in.metered_farm_power_w);
    }
  }
}

void PowerDispatcher::integrate(double dt_s, Step& st) {
  const double alpha =
      p_.response_time_constant_s > 0 ? 1.0 - std::exp(-dt_s / p_.response_time_constant_s) : 1.0;
  double model_sum_w = 0;
  for (std::size_t i = 0; i < size(); ++i) {
    TurbineState& t = state_.turbines[i];
    if (now_.cls[i] == Class::kLost) {
      t.model_w = capability_of(i, Class::kLost);  // l_i: the same on both sides of e_I
      model_sum_w += t.model_w;
      continue;
    }
    if (st.first || returning(i, st.first) || now_.cls[i] == Class::kThrust) {
      t.model_w = t.last_valid.power_w;
    } else {
      t.model_w += alpha * (std::min(t.reference_w, capability_of(i, now_.cls[i])) - t.model_w);
    }
    model_sum_w += t.model_w;
  }
  if (p_.redistribution && !st.first) {
    state_.integral_model_w += alpha * (state_.integral_w - state_.integral_model_w);
    const double e_i = model_sum_w - state_.integral_model_w - st.farm_power_w;
    const bool all_saturated = st.active == 0 || st.saturated == st.active;
    st.frozen =
        (e_i > 0 && (all_saturated || state_.infeasible)) || (e_i < 0 && state_.command_w <= 0);
    if (!st.frozen && std::isfinite(p_.integral_time_s)) {
      state_.integral_w += dt_s * e_i / p_.integral_time_s;
    }
    state_.integral_w =
        clip(state_.integral_w, -st.demand_w, std::max(0.0, st.capability_w - st.demand_w));
  } else {
    state_.integral_w = 0;
    state_.integral_model_w = 0;
  }
  st.command_w = std::max(0.0, st.demand_w + state_.integral_w);
}

void PowerDispatcher::transfer(double dt_s, const Step& st, Outputs& out) {
  const bool bumpless = p_.transfer_time_constant_s > 0;
  const double beta = bumpless ? std::exp(-dt_s / p_.transfer_time_constant_s) : 0.0;
  for (std::size_t i = 0; i < size(); ++i) {
    TurbineState& t = state_.turbines[i];
    const double rated = p_.rated_power_w[i];
    t.transfer_w *= beta;
    if (bumpless && st.event) {
      if (returning(i, st.first)) {  // back from lost: start from the power it gives now
        t.transfer_w = clip(t.last_valid.power_w, 0.0, rated) - target_[i];
      } else if (now_.cls[i] == Class::kLost && p_.lost_power_fraction > 0) {
        // A lost turbine in its local safe mode follows no reference: its reference is what it
        // gives (l_i), so that an agent that comes back finds the demand its turbine runs at,
        // not a transfer in progress. (f_lost = 0: a turbine whose statuses are lost may still
        // follow its references, which then move bumplessly.)
        t.transfer_w = 0;
      } else if (now_.held[i] && !old_.held[i]) {  // q_i is the reference in force
        t.transfer_w = 0;
      } else {
        t.transfer_w += old_target_[i] - target_[i];
      }
    }
    if (now_.held[i]) t.held_reference_w = target_[i];  // follows the share up, the excess down
    double ref = clip(target_[i] + t.transfer_w, 0.0, rated);
    if (!std::isfinite(ref)) {  // cannot happen with validated inputs; never send it
      record(st.k, static_cast<int>(i), "non-finite reference replaced by the last one", ref);
      ref = t.reference_w;
      t.transfer_w = 0;
    }
    t.reference_w = ref;
    t.cls = now_.cls[i];
    t.limited = now_.limited[i] != 0;
    t.held = now_.held[i] != 0;

    TurbineDispatch& o = out.turbines[i];
    o.power_reference_w = ref;
    o.share_w = share_[i];
    o.allocated_w = allocated_[i];
    o.redistributed_w = redistributed_[i];
    o.transfer_w = t.transfer_w;
    o.capability_w = capability_[i];
    o.held_reference_w = t.held ? t.held_reference_w : 0.0;
  }
}

PowerDispatcher::Outputs PowerDispatcher::step(const Inputs& in, double dt_s) {
  check_inputs(in, dt_s);
  const std::size_t n = size();
  Outputs out;
  out.turbines.resize(n);
  Step st;
  st.k = in.step;
  st.demand_w = accept_demand(st.k, in.demand_w);
  st.first = !state_.started;
  classify(in, st, out);
  measure(in, st);
  integrate(dt_s, st);
  // The allocation of this step's classes, and, when a class changed, of last step's with this
  // step's inputs: the difference is what the bumpless transfer takes over.
  const Allocation a =
      allocate(st.command_w, now_, share_, target_, allocated_, redistributed_, capability_);
  if (st.event) {
    allocate(st.command_w, old_, old_share_, old_target_, old_allocated_, old_redistributed_,
             old_capability_);
  }
  transfer(dt_s, st, out);

  const double eps_w = 1e-9 * std::max(1.0, st.command_w);
  state_.infeasible = a.deficit_w > a.headroom_w + eps_w;
  state_.command_w = st.command_w;
  state_.started = true;
  ++state_.steps;

  out.demand_w = st.demand_w;
  out.farm_power_w = st.farm_power_w;
  out.farm_error_w = st.demand_w - st.farm_power_w;
  out.integral_w = state_.integral_w;
  out.command_w = st.command_w;
  out.capability_w = st.capability_w;
  out.deficit_w = a.deficit_w;
  out.redistributed_w = a.redistributed_w;
  out.shortfall_w = std::max(0.0, a.deficit_w - a.redistributed_w);
  out.saturated_count = static_cast<int>(st.saturated);
  out.lost_count = static_cast<int>(n - st.active);
  out.integrator_frozen = st.frozen;
  out.infeasible = state_.infeasible;
  return out;
}

}  // namespace farm::farmctl
