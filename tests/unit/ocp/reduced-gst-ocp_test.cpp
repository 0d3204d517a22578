// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/ocp/reduced-gst-ocp.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "kfb/errors.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/ocp/lqr.hpp"
#include "kfb/ocp/open-loop-solver.hpp"

namespace {

// With every mode kept the reduced problem is the full one in other coordinates: its LQR value
// of the projected state is the full value. With few modes, rest starts (rigid translations,
// represented exactly) keep their value to a relative error that shrinks with the modes.
TEST(ReducedGstOcp, EveryModeGivesTheFullLqrValueAndFewModesConverge) {
  const kfb::GstModel model;
  const kfb::Lqr full(model);
  const std::vector<Eigen::VectorXd> starts = {model.startState(8, 4, 0, 0),
                                               model.startState(9, 0, -3, 5)};
  const int all = model.numReducedDofs() - 2;
  const auto every = kfb::reduceGstModel(model, all);
  const kfb::Lqr exact(kfb::makeReducedGstOcp(model, every));
  for (const auto& x : starts)
    EXPECT_NEAR(exact.value(every.projectState(x)), full.value(x), 1e-10 * full.value(x));

  const Eigen::VectorXd rest = starts.front();
  double previous = HUGE_VAL;
  for (int modes : {2, 6, 12}) {
    const auto cb = kfb::reduceGstModel(model, modes);
    const auto ocp = kfb::makeReducedGstOcp(model, cb);
    EXPECT_EQ(ocp.stateDim(), 2 * (modes + 2));
    EXPECT_TRUE(ocp.hasConstraints());
    const double error =
        std::abs(kfb::Lqr(ocp).value(cb.projectState(rest)) - full.value(rest)) / full.value(rest);
    EXPECT_LE(error, previous) << modes;
    previous = error;
  }
  EXPECT_LT(previous, 1e-4);
}

// The open loop with the obstacle, from a start that runs into the ball: with every mode the
// reduced solve is the full one in other coordinates; with a few modes its cost is close.
TEST(ReducedGstOcp, EveryModeGivesTheFullOpenLoopCostWithTheObstacle) {
  const kfb::GstModel model;
  kfb::OpenLoopOptions options;
  options.rel_tol = 1e-8;
  const Eigen::VectorXd x0 = model.startState(9, 0, 0, 0);
  const auto full = kfb::OpenLoopSolver(model, options).solve(x0);
  ASSERT_TRUE(full.converged()) << full.message;
  ASSERT_GT(full.max_penetration, -1.0);
  for (int modes : {model.numReducedDofs() - 2, 8}) {
    const auto cb = kfb::reduceGstModel(model, modes);
    const auto reduced =
        kfb::OpenLoopSolver(kfb::makeReducedGstOcp(model, cb), options).solve(cb.projectState(x0));
    ASSERT_TRUE(reduced.converged()) << reduced.message;
    const double error = std::abs(reduced.cost - full.cost) / full.cost;
    EXPECT_LE(error, modes == 8 ? 1e-4 : 1e-10) << modes;
    EXPECT_NEAR(reduced.max_penetration, full.max_penetration, modes == 8 ? 1e-3 : 1e-8) << modes;
  }
}

TEST(ReducedGstOcp, AReductionOfAnotherModelIsRefused) {
  const kfb::GstModel model;
  kfb::GstParameters p;
  p.mesh.nx = 6;
  const kfb::GstModel other(p);
  EXPECT_THROW(kfb::makeReducedGstOcp(model, kfb::reduceGstModel(other, 2)), kfb::InvalidArgument);
}

}  // namespace
