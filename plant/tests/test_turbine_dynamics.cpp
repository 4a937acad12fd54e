// TurbineDynamics: the rotor's aerodynamic damping of the tower (the tower-top velocity in the
// relative wind), the electrical power P = eta tau_g omega_g on a turbine with eta < 1, and the
// tower-base moment M = k x_t h_hub (= F_T h_hub at steady state).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/signals/signal.h"
#include "paths.h"
#include "plant/farm_plant.h"
#include "plant/node/closed_loop_trim.h"
#include "plant/trim/steady_state.h"

using namespace farm;
using S = plant::TurbineState;

namespace {

struct Turbine {
  explicit Turbine(const std::string& name)
      : turbine(core::load_turbine_config(test::config("turbines/" + name + ".yaml"))),
        controller_cfg(control::load_controller_config(
            test::config("controllers/" + name + ".yaml"), turbine)),
        controller(controller_cfg, turbine, 0.05) {}
  plant::SteadyState trim(double wind_m_s) const {
    return plant::trim(plant::TurbineDynamics(turbine), sim::baseline_operating_law(controller),
                       wind_m_s);
  }
  core::TurbineConfig turbine;
  control::ControllerConfig controller_cfg;
  control::BaselineController controller;
};

// Free decay of the tower from x0 (the tower displaced by dx from x0's deflection), commands
// held at `inputs`, constant wind, in the plant's integrator advanced one control step
// (0.05 s) at a time as in a run: the damping ratio from the logarithmic decrement of the
// displacement's peaks about x0's deflection, zeta = delta / sqrt(4 pi^2 + delta^2),
// delta = ln(A_first / A_last) / cycles. (The integrator restarts at every step, at first
// order: at 0.05 s steps that adds about 0.0002 to the DTU tower's zeta, 0.9 % of its
// structural 0.019; a fixed-step RK4 of the same derivatives gives 0.019000 exactly.)
double free_decay_damping_ratio(const core::TurbineConfig& cfg,
                                const std::array<double, S::kSize>& x0,
                                const plant::TurbineInputs& inputs, double dx_m) {
  plant::FarmPlant plant({plant::TurbineDynamics(cfg)}, {core::make_constant(inputs.wind_m_s)});
  std::vector<double> x(x0.begin(), x0.end());
  x[S::kTowerTopDisp] += dx_m;
  plant.reset(0.0, x);
  plant.set_commands(0, inputs.pitch_command_rad, inputs.torque_command_n_m);
  const double dt = 0.05, period_s = 1.0 / cfg.tower.frequency_hz;
  std::vector<double> d;
  for (int k = 1; k * dt <= 8.0 * period_s; ++k) {
    plant.advance_to(k * dt);
    d.push_back(plant.state()[S::kTowerTopDisp] - x0[S::kTowerTopDisp]);
  }
  // Peaks of the displacement, refined by a parabola through the sample and its neighbours.
  std::vector<double> peaks;
  for (std::size_t i = 1; i + 1 < d.size(); ++i) {
    if (d[i] > d[i - 1] && d[i] >= d[i + 1] && d[i] > 0) {
      const double a = d[i - 1], b = d[i], c = d[i + 1];
      const double den = a - 2 * b + c;
      peaks.push_back(den < 0 ? b - 0.125 * (a - c) * (a - c) / den : b);
    }
  }
  EXPECT_GE(peaks.size(), 6u);
  if (peaks.size() < 2) return 0.0;
  const double cycles = static_cast<double>(peaks.size() - 1);
  const double delta = std::log(peaks.front() / peaks.back()) / cycles;
  return delta / std::sqrt(4 * M_PI * M_PI + delta * delta);
}

}  // namespace

// The tower rings down faster with the rotor operating than without aerodynamic forces: the
// thrust falls when the tower top moves downwind (v_rel = v - x_t_dot), a damper of
// dF_T/dv_rel (at the held rotor speed and pitch) on top of the structure's. For the
// single-degree-of-freedom tower, zeta = zeta_s + (dF_T/dv) / (2 m omega_n); the DTU 10 MW at
// 8 m/s: zeta_s = 0.019, dF_T/dv = 1.23e5 N s/m, zeta = 0.0661 (measured 0.0661; the rotor
// speed's own response changes it by under 1 %). Without the tower-top velocity in v_rel the
// ring decays with zeta_s only.
TEST(TurbineDynamics, TowerRingDecaysUnderTheRotorsAerodynamicDamping) {
  const Turbine t("dtu10mw");
  const auto& cfg = t.turbine;
  const double v = 8.0;
  const auto st = t.trim(v);
  const plant::TurbineDynamics dyn(cfg);
  const double omega_r = st.x[S::kRotorSpeed], pitch = st.x[S::kPitch];
  const double dv = 1e-3;
  const double dfdv =
      (dyn.aero(omega_r, pitch, v + dv).thrust_n - dyn.aero(omega_r, pitch, v - dv).thrust_n) /
      (2 * dv);
  ASSERT_GT(dfdv, 0.0);
  const double omega_n = 2 * M_PI * cfg.tower.frequency_hz;
  const double zeta_s = cfg.tower.damping_ratio;
  const double zeta_expected = zeta_s + dfdv / (2 * cfg.tower.modal_mass_kg * omega_n);

  const double zeta_operating = free_decay_damping_ratio(cfg, st.x, st.inputs, 0.2);
  EXPECT_NEAR(zeta_operating / zeta_expected, 1.0, 0.05)
      << "operating rotor: zeta " << zeta_operating << ", expected " << zeta_expected
      << " (structural " << zeta_s << ")";
  EXPECT_GT(zeta_operating, 2.5 * zeta_s) << "no aerodynamic damping of the tower";

  // The same ring without aerodynamic forces (no air, no generator torque: the rotor coasts):
  // the structure's damping alone, which checks the decrement measurement itself.
  core::TurbineConfig no_aero = cfg;
  no_aero.air_density_kg_m3 = 0.0;
  auto x0 = st.x;
  x0[S::kGenTorque] = 0.0;
  x0[S::kTowerTopDisp] = 0.0;
  plant::TurbineInputs parked = st.inputs;
  parked.torque_command_n_m = 0.0;
  const double zeta_no_aero = free_decay_damping_ratio(no_aero, x0, parked, 0.2);
  EXPECT_NEAR(zeta_no_aero / zeta_s, 1.0, 0.02) << "without aero: zeta " << zeta_no_aero;
}

// The rotor sees the wind relative to the moving tower top: v_rel = v - x_t_dot.
TEST(TurbineDynamics, AeroLoadsUseTheWindRelativeToTheTowerTop) {
  const Turbine t("dtu10mw");
  const auto st = t.trim(8.0);
  const plant::TurbineDynamics dyn(t.turbine);
  auto x = st.x;
  x[S::kTowerTopVel] = 0.5;  // moving downwind
  const auto y = dyn.outputs(x.data(), st.inputs);
  EXPECT_DOUBLE_EQ(y.aero.relative_wind_m_s, 7.5);
  EXPECT_DOUBLE_EQ(y.aero.thrust_n, dyn.aero(x[S::kRotorSpeed], x[S::kPitch], 7.5).thrust_n);
  double xdot[S::kSize];
  dyn.derivatives(x.data(), st.inputs, xdot);
  const double thrust = dyn.aero(x[S::kRotorSpeed], x[S::kPitch], 7.5).thrust_n;
  const double m = t.turbine.tower.modal_mass_kg;
  EXPECT_NEAR(xdot[S::kTowerTopVel],
              (thrust - t.turbine.tower.damping_n_s_m() * 0.5 -
               t.turbine.tower.stiffness_n_m() * x[S::kTowerTopDisp]) /
                  m,
              1e-9 * thrust / m);
}

// NREL 5 MW, eta = 0.944: P_el = eta tau_g omega_g, the efficiency applied once. At a given
// state: omega_r = 1.2 rad/s (omega_g = 97 * 1.2 = 116.4 rad/s), tau_g = 40 kN m:
// P_el = 0.944 * 40000 * 116.4 = 4395264 W. Trimmed above rated under the baseline controller
// (constant power: tau_g = P_rated / (eta omega_g)): P_el = 5 MW, the shaft 5 MW / 0.944.
TEST(TurbineDynamics, ElectricalPowerIsEfficiencyTimesGeneratorTorqueTimesSpeed) {
  const Turbine t("nrel5mw");
  const double eta = t.turbine.drivetrain.generator_efficiency;
  ASSERT_EQ(eta, 0.944);
  const plant::TurbineDynamics dyn(t.turbine);
  std::array<double, S::kSize> x{};
  x[S::kRotorSpeed] = 1.2;
  x[S::kGenTorque] = 40.0e3;
  plant::TurbineInputs u;
  u.wind_m_s = 10.0;
  const auto y = dyn.outputs(x.data(), u);
  EXPECT_DOUBLE_EQ(y.generator_speed_rad_s, 116.4);
  EXPECT_NEAR(y.electrical_power_w, 4395264.0, 1e-6);

  const auto st = t.trim(16.0);
  ASSERT_TRUE(st.pitching);
  const double shaft_w = st.outputs.generator_torque_n_m * st.outputs.generator_speed_rad_s;
  EXPECT_NEAR(st.outputs.electrical_power_w, t.turbine.generator.rated_power_w, 1.0);
  EXPECT_NEAR(shaft_w, t.turbine.generator.rated_power_w / eta, 1.0);
  EXPECT_NEAR(st.outputs.electrical_power_w, eta * shaft_w, 1e-6 * shaft_w);
}

// In steady state the tower carries the thrust: k x_t = F_T, so M_yt = k x_t h_hub = F_T h_hub.
TEST(TurbineDynamics, TowerBaseMomentIsThrustTimesHubHeightInSteadyState) {
  for (const char* name : {"dtu10mw", "nrel5mw"}) {
    const Turbine t(name);
    for (double v : {7.0, 11.0, 16.0}) {
      const auto st = t.trim(v);
      const double f = st.outputs.aero.thrust_n, h = t.turbine.rotor.hub_height_m;
      EXPECT_NEAR(st.outputs.tower_base_moment_n_m, f * h, 1e-9 * f * h) << name << " " << v;
    }
  }
}
