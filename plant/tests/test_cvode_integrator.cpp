// CvodeIntegrator's block-diagonal linear solver (plant/integrator/block_diagonal_*.h) against
// analytic solutions, against the band solver on a farm, and for determinism and its work count.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include "paths.h"
#include "plant/farm_plant.h"
#include "plant/integrator/block_diagonal_matrix.h"
#include "plant/integrator/block_diagonal_solver.h"
#include "plant/integrator/cvode_integrator.h"
#include "plant/node/closed_loop_trim.h"
#include "plant/trim/steady_state.h"

using namespace farm;
using plant::CvodeIntegrator;
using plant::IntegratorOptions;

namespace {

// Three uncoupled 3-state blocks: a damped oscillator (x, v) and a stiff decay z,
//   x' = v,  v' = -w^2 x - 2 zeta w v,  z' = -lambda z,
// each with its own w, zeta, lambda. Underdamped, so with w_d = w sqrt(1 - zeta^2):
//   x(t) = e^{-zeta w t} (x0 cos(w_d t) + (v0 + zeta w x0) / w_d sin(w_d t)),  z = z0 e^{-lambda
//   t}.
struct LinearBlocks {
  static constexpr int kBlock = 3;
  static constexpr int kBlocks = 3;
  double w[kBlocks] = {2.0, 5.0, 11.0};
  double zeta[kBlocks] = {0.05, 0.2, 0.5};
  double lambda[kBlocks] = {1e3, 3e3, 1e4};  // stiff: BDF with a Newton matrix, not explicit
  double x0[kBlocks] = {1.0, -0.5, 0.2};
  double v0[kBlocks] = {0.0, 2.0, -1.0};
  double z0[kBlocks] = {1.0, 2.0, -3.0};

  void rhs(const double* y, double* ydot) const {
    for (int k = 0; k < kBlocks; ++k) {
      const double* yk = y + k * kBlock;
      double* dk = ydot + k * kBlock;
      dk[0] = yk[1];
      dk[1] = -w[k] * w[k] * yk[0] - 2 * zeta[k] * w[k] * yk[1];
      dk[2] = -lambda[k] * yk[2];
    }
  }
  std::vector<double> initial() const {
    std::vector<double> y;
    for (int k = 0; k < kBlocks; ++k) y.insert(y.end(), {x0[k], v0[k], z0[k]});
    return y;
  }
  std::vector<double> exact(double t) const {
    std::vector<double> y;
    for (int k = 0; k < kBlocks; ++k) {
      const double a = zeta[k] * w[k], wd = w[k] * std::sqrt(1 - zeta[k] * zeta[k]);
      const double c = x0[k], s = (v0[k] + a * x0[k]) / wd, e = std::exp(-a * t);
      const double x = e * (c * std::cos(wd * t) + s * std::sin(wd * t));
      const double v = e * (-a * (c * std::cos(wd * t) + s * std::sin(wd * t)) +
                            wd * (-c * std::sin(wd * t) + s * std::cos(wd * t)));
      y.insert(y.end(), {x, v, z0[k] * std::exp(-lambda[k] * t)});
    }
    return y;
  }
};

// A farm of DTU 10 MW turbines trimmed at different winds, then left with their commands frozen
// while each rotor's wind ramps away from its trim wind (a nonlinear transient of every state).
struct Farm {
  core::TurbineConfig turbine = core::load_turbine_config(test::config("turbines/dtu10mw.yaml"));
  control::ControllerConfig controller_cfg =
      control::load_controller_config(test::config("controllers/dtu10mw.yaml"), turbine);
  std::vector<plant::TurbineDynamics> dynamics;
  std::vector<core::SignalPtr> winds;
  std::vector<double> x0;
  std::vector<plant::TurbineInputs> commands;

  static double wind(int j) { return 6.5 + 0.5 * j; }  // 6.5 .. 15 m/s: below and above rated

  explicit Farm(int n) {
    control::BaselineController controller(controller_cfg, turbine, 0.05);
    const auto law = sim::baseline_operating_law(controller);
    const plant::TurbineDynamics dyn(turbine);
    std::vector<plant::SteadyState> trims;
    for (int j = 0; j < 18; ++j) trims.push_back(plant::trim(dyn, law, wind(j)));
    for (int i = 0; i < n; ++i) {
      const double v = wind(i % 18);
      const auto& st = trims[i % 18];
      dynamics.push_back(dyn);
      winds.push_back(core::make_ramps({0.5, 2.0 + 0.04 * (i % 100), 7.0}, {v, v + 2.0, v - 1.0}));
      x0.insert(x0.end(), st.x.begin(), st.x.end());
      commands.push_back(st.inputs);
    }
  }

  IntegratorOptions options(bool block) const {
    IntegratorOptions o = plant::FarmPlant::options_for(dynamics, 1e-7);
    if (!block) {
      o.block_size = 0;
      o.band_half_width = plant::TurbineState::kSize - 1;
    }
    return o;
  }

  // The states after every 0.05 s control step up to duration_s, appended.
  std::vector<double> run(plant::FarmPlant& p, double duration_s) const {
    p.reset(0.0, x0);
    for (int i = 0; i < p.turbine_count(); ++i) {
      p.set_commands(i, commands[i].pitch_command_rad, commands[i].torque_command_n_m);
    }
    std::vector<double> trajectory;
    const int steps = static_cast<int>(std::lround(duration_s / 0.05));
    for (int k = 1; k <= steps; ++k) {
      p.advance_to(k * 0.05);
      trajectory.insert(trajectory.end(), p.state().begin(), p.state().end());
    }
    return trajectory;
  }
};

// max_i |a_i - b_i| / (|b_i| + range_i): relative, with each state's working range (a million
// times its absolute tolerance, FarmPlant::options_for) as the floor for states that pass zero.
double max_relative_difference(const std::vector<double>& a, const std::vector<double>& b,
                               const std::vector<double>& atol) {
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double range = 1e6 * atol[i % atol.size()];
    worst = std::max(worst, std::abs(a[i] - b[i]) / (std::abs(b[i]) + range));
  }
  return worst;
}

}  // namespace

TEST(BlockDiagonalIntegrator, LinearBlocksFollowTheAnalyticSolution) {
  const LinearBlocks sys;
  IntegratorOptions o;
  o.relative_tolerance = 1e-9;
  o.absolute_tolerances.assign(LinearBlocks::kBlock * LinearBlocks::kBlocks, 1e-12);
  o.block_size = LinearBlocks::kBlock;
  CvodeIntegrator in(
      LinearBlocks::kBlock * LinearBlocks::kBlocks,
      [&](double, const double* y, double* ydot) { sys.rhs(y, ydot); }, o);
  in.reset(0.0, sys.initial());
  double worst = 0;
  for (int k = 1; k <= 100; ++k) {  // 5 s in 0.05 s steps, restarted at every step
    const double t = k * 0.05;
    in.advance_to(t);
    const auto exact = sys.exact(t);
    for (std::size_t i = 0; i < exact.size(); ++i) {
      worst = std::max(worst, std::abs(in.state()[i] - exact[i]));
    }
  }
  // The states are O(1): a global error a few hundred times the local tolerance at most.
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(in.internal_steps(), 100);
}

TEST(BlockDiagonalIntegrator, SolverFactorsWithPivotingAndSolves) {
  // Two 3 x 3 blocks, each with a zero on the diagonal, so the LU must swap rows.
  SUNContext ctx = nullptr;
  ASSERT_EQ(SUNContext_Create(nullptr, &ctx), 0);
  SUNMatrix A = plant::make_block_diagonal_matrix(6, 3, ctx);
  const double blocks[2][9] = {{0, 2, 1, 1, 0, 3, 4, 1, 0},  // column-major
                               {0, 0, 5, 1, 2, 0, 3, 1, 1}};
  for (int k = 0; k < 2; ++k)
    std::memcpy(plant::block_diagonal_block(A, k), blocks[k], sizeof blocks[k]);
  SUNMatrix A0 = SUNMatClone(A);
  ASSERT_EQ(SUNMatCopy(A, A0), 0);
  N_Vector x = N_VNew_Serial(6, ctx), b = N_VNew_Serial(6, ctx), r = N_VNew_Serial(6, ctx);
  const double rhs[6] = {1, -2, 3, 0.5, 4, -1};
  for (int i = 0; i < 6; ++i) NV_Ith_S(b, i) = rhs[i];
  SUNLinearSolver S = plant::make_block_diagonal_solver(x, A, ctx);
  ASSERT_EQ(SUNLinSolInitialize(S), 0);
  ASSERT_EQ(SUNLinSolSetup(S, A), 0);
  ASSERT_EQ(SUNLinSolSolve(S, A, x, b, 0.0), 0);
  ASSERT_EQ(SUNMatMatvec(A0, x, r), 0);  // r = A x should give b back
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(NV_Ith_S(r, i), rhs[i], 1e-14) << i;
  // A singular block is reported as a recoverable LU failure at its global column.
  SUNMatZero(A);
  for (int k = 0; k < 2; ++k)
    std::memcpy(plant::block_diagonal_block(A, k), blocks[k], sizeof blocks[k]);
  plant::block_diagonal_block(A, 1)[2] = 0.0;  // block 1, first column all zero
  EXPECT_EQ(SUNLinSolSetup(S, A), SUNLS_LUFACT_FAIL);
  EXPECT_EQ(SUNLinSolLastFlag(S), 4);
  SUNLinSolFree(S);
  N_VDestroy(x);
  N_VDestroy(b);
  N_VDestroy(r);
  SUNMatDestroy(A0);
  SUNMatDestroy(A);
  SUNContext_Free(&ctx);
}

class BlockDiagonalFarm : public ::testing::TestWithParam<int> {};

TEST_P(BlockDiagonalFarm, FollowsTheBandSolver) {
  const Farm farm(GetParam());
  plant::FarmPlant band(farm.dynamics, farm.winds, farm.options(false));
  plant::FarmPlant block(farm.dynamics, farm.winds, farm.options(true));
  const auto a = farm.run(block, 10.0), b = farm.run(band, 10.0);
  // Same physics: the solvers differ only in their rounding, far inside the tolerances.
  const double difference = max_relative_difference(a, b, farm.options(true).absolute_tolerances);
  EXPECT_LT(difference, 1e-6);
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", difference);
  RecordProperty("max_relative_difference", text);  // in --gtest_output=xml
  std::size_t identical = 0;
  for (std::size_t i = 0; i < a.size(); ++i) identical += a[i] == b[i];
  RecordProperty("bit_identical_fraction",
                 std::to_string(static_cast<double>(identical) / static_cast<double>(a.size())));
  // It moved: the ramps of wind took the rotors well away from their trim speeds.
  double moved = 0;
  for (std::size_t i = 0; i < a.size(); i += plant::TurbineState::kSize) {
    const double omega0 = farm.x0[i % farm.x0.size() + plant::TurbineState::kRotorSpeed];
    moved = std::max(moved, std::abs(a[i + plant::TurbineState::kRotorSpeed] / omega0 - 1));
  }
  EXPECT_GT(moved, 0.02);
}

TEST_P(BlockDiagonalFarm, TakesNoMoreRhsEvaluationsThanBand) {
  const Farm farm(GetParam());
  plant::FarmPlant band(farm.dynamics, farm.winds, farm.options(false));
  plant::FarmPlant block(farm.dynamics, farm.winds, farm.options(true));
  farm.run(block, 10.0);
  farm.run(band, 10.0);
  const auto& bi = block.integrator();
  const auto& ba = band.integrator();
  RecordProperty("rhs_block", std::to_string(bi.rhs_evaluations()));
  RecordProperty("rhs_band", std::to_string(ba.rhs_evaluations()));
  RecordProperty("steps_block", std::to_string(bi.internal_steps()));
  RecordProperty("steps_band", std::to_string(ba.internal_steps()));
  EXPECT_LE(static_cast<double>(bi.rhs_evaluations()), 1.2 * ba.rhs_evaluations());
  EXPECT_LE(static_cast<double>(bi.internal_steps()), 1.2 * ba.internal_steps());
}

INSTANTIATE_TEST_SUITE_P(Turbines, BlockDiagonalFarm, ::testing::Values(5, 100));

TEST(BlockDiagonalIntegrator, IdenticalRunsAreBitIdentical) {
  const Farm farm(5);
  plant::FarmPlant p1(farm.dynamics, farm.winds, farm.options(true));
  plant::FarmPlant p2(farm.dynamics, farm.winds, farm.options(true));
  const auto a = farm.run(p1, 5.0), b = farm.run(p2, 5.0);
  const auto c = farm.run(p1, 5.0);  // the same plant again, after a reset
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.data(), c.data(), a.size() * sizeof(double)), 0);
}

TEST(BlockDiagonalIntegrator, FarmPlantIntegratesBlockDiagonal) {
  const Farm farm(2);
  const auto o = plant::FarmPlant::options_for(farm.dynamics, 1e-7);
  EXPECT_EQ(o.block_size, plant::TurbineState::kSize);
  EXPECT_LT(o.band_half_width, 0);
}

TEST(BlockDiagonalIntegrator, RejectsABlockSizeThatDoesNotDivideTheSize) {
  IntegratorOptions o;
  o.absolute_tolerances.assign(10, 1e-6);
  const auto rhs = [](double, const double*, double* xdot) { std::fill(xdot, xdot + 10, 0.0); };
  o.block_size = 4;
  try {
    CvodeIntegrator in(10, rhs, o);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("block_size 4 does not divide the state size 10"));
  }
  o.block_size = -1;
  EXPECT_THROW(CvodeIntegrator(10, rhs, o), std::invalid_argument);
  o.block_size = 5;
  o.band_half_width = 4;  // two structures at once
  EXPECT_THROW(CvodeIntegrator(10, rhs, o), std::invalid_argument);
  o.band_half_width = -1;
  EXPECT_NO_THROW(CvodeIntegrator(10, rhs, o));
}
