#pragma once
// PowerDispatcher: the farm controller's dispatch law (docs/models.md, "Farm controller").
// Splits the farm command over the turbines, dispatches a load-constrained turbine at what it can
// give at its thrust limit and the healthy ones the rest, moves what saturated and lost turbines
// cannot deliver to the others in proportion to their headroom, and closes the loop on the farm
// power with integral action and anti-windup. One `step` per farm-controller period dt (M control
// steps). All powers in W.
//
// Per step, for turbine i (status: P_i measured power, P_av,i available-power estimate, mode):
//  Classification
//    lost_i       = no valid status yet, or alive == false, or k - k_status,i > stale_after_steps
//                   (k the current control step; a rejected status does not refresh k_status,i)
//    thrust_i     = not lost and mode_i == kThrustTracking (load-constrained)
//    normal_i     = otherwise
//    saturated_i  = thrust_i or P_i >= min(P_av,i, P_rated,i) - tol_i,
//                   tol_i = max(tol_w, tol_fraction min(P_av,i, P_rated,i))   (reported; and
//                   "every turbine saturated" freezes the integrator)
//    limited_i    = a finite thrust limit is in force (the health schedule's F_lim,i)
//    held_i       = (redistribution and hold_at_limit) and limited_i and not lost_i, from the
//                   first step it reports thrust tracking until its limit is lifted or it is lost
//                   (the load-constrained turbines, below)
//  Capability (what i can deliver now)
//    c_i = l_i (lost);  clip(P_i, 0, P_rated,i) (thrust: its limit allows what it gives now);
//          min(max(P_av,i, 0), P_rated,i) (normal)
//    l_i = min(clip(P_i, 0, P_rated,i), f_lost P_rated,i), P_i of its last valid status: what a
//          lost turbine still gives. f_lost = 0 (default): nothing. Real-time runs set it to the
//          turbines' safe derating (a turbine whose farm link drops holds min(its last demand,
//          f_safe P_rated) under its local controller), so the others do not make up for power
//          it still delivers, and the reference it finds when its agent comes back is that power.
//  Command and split
//    C = D + u,  D the demand, u the integral correction (below; u = 0 without redistribution)
//    s_i = C w_i / sum_j w_j,  w_i = P_av,i of its last valid status (split: proportional) or 1
//          (split: equal), over every turbine of the farm; all w = 0 falls back to equal
//  Load-constrained turbines: asked for what they give at their limit (hold_at_limit)
//    A turbine that reaches its thrust limit keeps the reference that took it there:
//      q_i = ref_i[k-1]  at the step held_i becomes true (clip(P_i, 0, P_rated,i) when it
//                        returns from lost, or at the first step unless the references in force
//                        were given: set_references_in_force)
//      t_i = q_i                (thrust tracking: the reference is held constant)
//      t_i = max(q_i, s_i)      (limit in force, loop open: e.g. a gust raised what the limit
//                               allows; it is asked for its share if that is more, and q_i
//                               follows: q_i = t_i after every step)
//      g_i = min(t_i, c_i)      expected delivery: P_i while thrust tracking
//    Why: the turbine's own thrust loop gives P_dem = P_ref - u with u >= 0 (the seed paper's
//    switching law, switching_thrust_controller.h) and opens once P_ref is below what the limit
//    allows. Sent its share s_i, a constrained turbine falls out of thrust tracking whenever s_i
//    drops under that (proportional split: the downstream P_av rise as its wake weakens; or the
//    demand falls), and then gives less than it can.
//    Held at q_i >= P_i its loop stays closed and keeps it at its limit whatever its share does.
//    Constant, not P_av,i or rated: every change of P_ref reaches P_dem at once and its integral
//    (DTU 10 MW: K_I ~ 1.6 W/(N s)) removes it only over ~10 s, so a moving reference is a
//    thrust error (a ramp r gives r / K_I); nor P_i + margin: that closes a second, undamped
//    loop around the turbine's integrator. q_i is continuous with the reference in force (no
//    jump at entry).
//  Redistribution (water-filling in one pass)
//    d_i = s_i - l_i (lost: signed),  s_i - g_i (held: signed; < 0 when its limit allows more
//          than its share),
//          max(0, s_i - c_i) (otherwise)                               deficit
//    givers = normal turbines that are not limited (or all normal, not held ones with
//          limited_turbines_take_over); for them
//      h_i = max(0, c_i - s_i)   headroom,   f_i = min(s_i, c_i)   what can be taken off
//    A turbine under a thrust limit is not asked to take over others' power: it is the healthy
//    ones' job, and more power raises its thrust (it would go into its limit on others' behalf).
//    R = sum d_i,  H = sum h_i,  F = sum f_i
//    R >= 0:  X = min(R, H),   x_i = X h_i / H  (x_i <= h_i: nobody is asked for more than it
//                                                has; infeasible when R > H)
//    R < 0:   X = max(R, -F),  x_i = X f_i / F  (the constrained turbines give more than their
//                                                shares: the healthy ones give that much less,
//                                                in proportion to what they give)
//             and if R < -F (E = -R - F > 0: even with the healthy ones at 0 the constrained ones
//             give more than C) the held ones are scaled down: g_i = t_i = g_i (1 - E / sum g_held)
//    target t_i = l_i (lost),  as above (held),  min(s_i, c_i) + x_i (givers, R < 0),
//                 s_i + x_i (otherwise)
//    expected delivery g_i = l_i (lost), min(t_i, c_i);  sum g_i = C whenever R <= H (the sum
//    rule), = C - (R - X) when R > H.
//  Without redistribution (the study's baseline) x_i = 0, nobody is held and t_i = s_i for every
//  turbine, lost ones included: each keeps its share, and u = 0.
//  Bumpless transfer
//    ref_i = clip(t_i + b_i, 0, P_rated,i),  b_i[k] = b_i[k-1] exp(-dt / T_b) + jump_i
//    When any turbine's class (lost / thrust / normal), limited or held flag changes,
//    jump_i = t_i(old classes) - t_i(new classes), both evaluated with this step's inputs, so no
//    reference jumps at the event and the new allocation is reached with time constant T_b.
//    A returning turbine (lost -> active) gets b_i = clip(P_i, 0, P_rated,i) - t_i: its
//    reference starts at the power it gives now. With f_lost > 0 a lost one gets b_i = 0: in
//    its local safe mode it follows no reference, which is l_i, what a returning agent finds. A
//    turbine becoming held gets b_i = 0: its reference q_i is the one in force. Per step a
//    reference moves by at most |b_i| (1 - exp(-dt/T_b)) <= s_max dt / T_b beyond what the demand
//    and capabilities move it. T_b = 0: immediate (no bumpless transfer). Saturated turbines that
//    are not held keep their share as reference (t_i = s_i): a greedy one produces P_av,i, a
//    thrust-limited one without hold_at_limit runs its own thrust loop below it. Neither chatters
//    between classes.
//  Integral action on the farm error (2-DOF: reference model, then integral)
//    P     = metered farm power if given, else sum over active i of P_i, plus sum over lost i of
//            l_i (modelled as delivered: m_i = l_i, so a lost turbine moves neither side of e_I)
//    m_i   = m_i + alpha (min(ref_i[k-1], c_i) - m_i),  alpha = 1 - exp(-dt / tau_m)
//            (first-order model of turbine i's power response; m_i = P_i when thrust-limited or
//            returning, and at the first step)
//    u_hat = u_hat + alpha (u[k-1] - u_hat)          (the part of sum m_i due to u)
//    e_I   = sum_active m_i - u_hat - P               (farm error not explained by the turbines'
//                                                     modelled response; at steady state with
//                                                     R <= H it is D - P, the farm error)
//    u     = clip(u + dt e_I / T_I,  -D,  max(0, sum_active c_i - D))
//    Anti-windup, stated: (a) back-calculation through the model: m_i saturates at c_i, so when
//    every turbine is at its capability e_I = -u_hat and u returns to 0 instead of winding up;
//    (b) conditional integration (SSC.m): no integration while e_I > 0 and every active turbine
//    is saturated or the previous allocation was infeasible (R > H), nor while e_I < 0 and C <= 0;
//    (c) clamping: u in [-D, max(0, sum c_i - D)], so C = D + u stays in [0, max(D, sum c_i)]:
//    the integral never asks for more than the farm can give, nor for less than nothing.
//    A held turbine changes none of this: it is thrust-limited (saturated, m_i = P_i, c_i = P_i),
//    so the integral acts through the healthy turbines only, as for any saturated one.
//    Gains: e_I sees u only through the turbines' real response P, so for a first-order turbine
//    lag tau the loop is tau s^2 + s + 1/T_I, stable for every T_I > 0 and critically damped at
//    T_I = 4 tau (the defaults: tau_m = 5 s, T_I = 20 s; keep T_I well above dt, the loop is
//    sampled). Without the reference model (e_I = D - P) the integral would also collect the
//    transient of every demand change and every transfer and give it back as overshoot.
//  Outputs: farm error e = D - P, per turbine ref_i, F_lim,i, s_i, g_i, x_i, b_i, q_i, flags; X is
//  the redistributed power (signed), R - X the shortfall nobody can deliver.
//
// Bad inputs never reach a reference: a demand that is NaN, infinite or negative is rejected
// (the last valid one is used, 0 at first); a status with a non-finite power or available power,
// a negative available power or a power outside [-P_rated, 2 P_rated] is rejected (the last valid
// status is used and ages, so a turbine that keeps sending garbage becomes lost); a thrust limit
// that is NaN or <= 0 is rejected (the last valid one is used, +inf at first). Each rejection is
// counted and recorded as an event for the caller to log. Every reference is finite and in
// [0, P_rated,i].
// Programming errors (dt not > 0, wrong vector sizes) throw std::invalid_argument.
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace farm::farmctl {

// The turbine controller's mode as it reports it (control::SwitchingThrustController::Mode has
// the same values; this library does not depend on the turbine agent).
enum class TurbineMode { kPowerTracking = 0, kThrustTracking = 1 };

enum class Split { kProportional, kEqual };

struct TurbineStatus {
  double power_w = 0;            // measured electrical power P_i
  double available_power_w = 0;  // the turbine's estimate P_av,i
  TurbineMode mode = TurbineMode::kPowerTracking;
  long step = 0;      // the control step the status belongs to
  bool alive = true;  // false: the turbine (or the bus) reports it down
};

struct DispatchEvent {
  long step = 0;
  int turbine = -1;  // index, -1 for the farm
  std::string what;
  double value = 0;
};

class PowerDispatcher {
 public:
  struct Parameters {
    std::vector<double> rated_power_w;  // per turbine, > 0; defines N
    Split split = Split::kProportional;
    bool redistribution = true;
    double integral_time_s = 20.0;                // T_I > 0; +inf: no integral action
    double response_time_constant_s = 5.0;        // tau_m >= 0
    double transfer_time_constant_s = 5.0;        // T_b >= 0
    long stale_after_steps = 60;                  // >= 0, in control steps
    double saturation_tolerance_fraction = 0.01;  // of c_i, in [0, 1)
    double saturation_tolerance_w = 10.0e3;       // >= 0
    bool limited_turbines_take_over = false;      // headroom of thrust-limited turbines counts
    bool hold_at_limit = true;  // a load-constrained turbine keeps the reference that took it
                                // to its limit (q_i above); false: it keeps its share
    double lost_power_fraction = 0.0;  // f_lost in [0, 1]: a lost turbine gives l_i (above)
  };

  enum class Class { kLost = 0, kNormal = 1, kThrust = 2 };

  struct TurbineState {
    bool ever_valid = false;
    TurbineStatus last_valid;
    double thrust_limit_n = std::numeric_limits<double>::infinity();  // last valid
    Class cls = Class::kLost;
    bool limited = false;         // a finite thrust limit was in force at the last step
    bool held = false;            // held at its limit at the last step
    double held_reference_w = 0;  // q_i
    double transfer_w = 0;        // b_i
    double model_w = 0;           // m_i
    double reference_w = 0;       // ref_i last sent
    long rejected_statuses = 0;
    long rejected_thrust_limits = 0;
  };
  struct State {
    bool started = false;
    bool references_known = false;  // set_references_in_force before the first step
    double integral_w = 0;          // u
    double integral_model_w = 0;    // u_hat
    double demand_w = 0;            // last valid demand
    bool infeasible = false;        // R > H at the last step
    double command_w = 0;           // C at the last step
    long rejected_demands = 0;
    long steps = 0;
    std::vector<TurbineState> turbines;
  };

  struct Inputs {
    long step = 0;  // current control step k
    double demand_w = 0;
    std::vector<TurbineStatus> turbines;         // latest status per turbine, size N
    std::vector<double> thrust_limit_n;          // per turbine (size N), or empty: no limits
    std::optional<double> metered_farm_power_w;  // point-of-connection meter, if any
  };
  struct TurbineDispatch {
    double power_reference_w = 0;  // ref_i, what is sent
    double thrust_limit_n = 0;     // F_lim,i, what is sent
    double share_w = 0;            // s_i
    double allocated_w = 0;        // g_i, expected delivery
    double redistributed_w = 0;    // x_i, taken over from others
    double transfer_w = 0;         // b_i
    double capability_w = 0;       // c_i
    double held_reference_w = 0;   // q_i (when held)
    bool saturated = false;
    bool thrust_limited = false;  // reports thrust tracking
    bool limited = false;         // a finite thrust limit is in force
    bool held = false;            // load-constrained: dispatched at what its limit allows
    bool lost = false;
    bool status_rejected = false;  // this step's status was rejected
  };
  struct Outputs {
    std::vector<TurbineDispatch> turbines;
    double demand_w = 0;         // D in use
    double farm_power_w = 0;     // P
    double farm_error_w = 0;     // D - P
    double integral_w = 0;       // u
    double command_w = 0;        // C = D + u
    double capability_w = 0;     // sum c_i over active turbines
    double deficit_w = 0;        // R (< 0: constrained turbines give more than their shares)
    double redistributed_w = 0;  // X (< 0: the healthy turbines give that much less)
    double shortfall_w = 0;      // max(0, R - X)
    int saturated_count = 0;
    int lost_count = 0;
    bool integrator_frozen = false;
    bool infeasible = false;  // R > H: the farm cannot give C
  };

  explicit PowerDispatcher(Parameters p);
  Outputs step(const Inputs& in, double dt_s);

  // The references the turbines run on before the first step (ref_i[-1]; e.g. the co-simulation's
  // start references): a turbine held at its limit at the first step then keeps that one (q_i)
  // instead of its power, so a farm that starts at its limits starts at rest. Before the first
  // step only; sizes must match (std::invalid_argument).
  void set_references_in_force(const std::vector<double>& reference_w);

  // Sum over the turbines that would be active at control step k of min(max(P_av,i, 0), P_rated,i)
  // (a rejected status falls back on the stored one), and whether all N are active. For demands
  // that depend on the available power (FarmDemand kAvailable, kFractionOfAvailable), evaluated
  // before `step` with the same statuses.
  struct Availability {
    double available_power_w = 0;
    bool all_reporting = false;
  };
  Availability availability(long step, const std::vector<TurbineStatus>& statuses) const;

  std::vector<DispatchEvent> take_events();
  std::size_t size() const { return p_.rated_power_w.size(); }
  const Parameters& parameters() const { return p_; }
  const State& state() const { return state_; }

 private:
  struct Allocation {
    double deficit_w = 0, headroom_w = 0, redistributed_w = 0;
  };
  struct Classes {
    std::vector<Class> cls;
    std::vector<char> limited, held;
  };
  // What one step carries from stage to stage.
  struct Step {
    long k = 0;          // control step
    bool first = false;  // the dispatcher's first step
    std::size_t active = 0, saturated = 0;
    bool event = false;  // a turbine's class, limited or held flag changed
    double demand_w = 0, farm_power_w = 0, capability_w = 0, command_w = 0;
    bool frozen = false;  // the integrator did not integrate
  };
  // The stages of step(), in order.
  void check_inputs(const Inputs& in, double dt_s) const;
  double accept_demand(long k, double demand_w);  // D, the last valid demand
  // Statuses, thrust limits, classes (lost, thrust, normal), limited and held flags.
  void classify(const Inputs& in, Step& st, Outputs& out);
  void measure(const Inputs& in, Step& st);  // P and sum c_i
  void integrate(double dt_s, Step& st);     // u and C, with the reference model and anti-windup
  void transfer(double dt_s, const Step& st, Outputs& out);  // bumpless transfer, ref_i
  bool returning(std::size_t i, bool first) const;           // lost at the last step, not now
  bool status_valid(std::size_t i, const TurbineStatus& s) const;
  // Capability, share, target and expected delivery of every turbine for the classes `c`.
  Allocation allocate(double command_w, const Classes& c, std::vector<double>& share,
                      std::vector<double>& target, std::vector<double>& allocated,
                      std::vector<double>& redistributed, std::vector<double>& capability) const;
  double capability_of(std::size_t i, Class c) const;
  bool gives_headroom(Class c, bool limited, bool held) const;
  void record(long step, int turbine, std::string what, double value);

  Parameters p_;
  State state_;
  std::vector<DispatchEvent> events_;
  // Scratch (not state: recomputed every step).
  Classes now_, old_;
  std::vector<double> share_, target_, allocated_, redistributed_, capability_;
  std::vector<double> old_share_, old_target_, old_allocated_, old_redistributed_, old_capability_;
};

}  // namespace farm::farmctl
