// SPDX-License-Identifier: BSD-3-Clause
// Links only KernelFeedback::headers (no compiled library): the model, the LQR and the open-loop
// solver instantiate without libkfb, and the model, its modal analysis and the open-loop
// collocation solve (PMP problem, block elimination, mesh adaptation) also run in float against
// double — what these use is instantiated for float here, not every template. (Instantiating
// every member of every template for float, or adding the LQR and VKOGA in float, took this one
// file from 1.5 to over 5 minutes of compile time.)
#include <cmath>

#include <gtest/gtest.h>

#include "kfb/kfb.hpp"

#ifdef KFB_EXPLICIT_INSTANTIATION
#error "the header-only test must not see KFB_EXPLICIT_INSTANTIATION"
#endif

namespace {

TEST(HeaderOnly, FloatModelAgreesWithDouble) {
  const kfb::GstModelTpl<double> md;
  const kfb::GstModelTpl<float> mf;
  EXPECT_EQ(md.stateDim(), mf.stateDim());
  EXPECT_NEAR(mf.totalMass(), md.totalMass(), 1e-5);
  const auto sd = kfb::ModalSpectrumTpl<double>::compute(md.stiffnessGS(), md.massGS());
  const auto sf = kfb::ModalSpectrumTpl<float>::compute(mf.stiffnessGS(), mf.massGS(), 1e-5f);
  EXPECT_EQ(sf.num_rigid_modes, 2);
  EXPECT_NEAR(sf.omega_min, sd.omega_min, 1e-3 * sd.omega_min);
  EXPECT_NEAR(sf.omega_max, sd.omega_max, 1e-3 * sd.omega_max);
}

TEST(HeaderOnly, LqrInstantiatesWithoutTheCompiledLibrary) {
  const kfb::LqrTpl<double> lqr{kfb::GstModelTpl<double>()};
  EXPECT_LE(lqr.solution().relative_residual, 1e-10);
}

// The collocation solve in float: without the obstacle its cost is the LQR value x0ᵀPx0 (in
// double) up to the horizon truncation (1e-7) and float's tolerance. (This test found the block
// elimination's singular-pivot guard too strict for float.)
TEST(HeaderOnlyFloat, OpenLoopSolveWithoutTheObstacleGivesTheLqrValue) {
  const kfb::GstModelTpl<float> model;
  kfb::OpenLoopOptionsTpl<float> options;
  options.with_obstacle = false;
  options.rel_tol = 1e-3f;  // float's round-off allows no tighter mesh control
  const auto result =
      kfb::OpenLoopSolverTpl<float>(model, options).solve(model.startState(8, 4, 0, 0));
  ASSERT_TRUE(result.converged()) << result.message;
  const kfb::LqrTpl<double> lqr{kfb::GstModelTpl<double>()};
  const double value = lqr.value(kfb::GstModelTpl<double>().startState(8, 4, 0, 0));
  EXPECT_NEAR(result.cost, value, 1e-3 * value);
}

}  // namespace
