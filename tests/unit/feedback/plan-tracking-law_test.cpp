// SPDX-License-Identifier: BSD-3-Clause
// The law that tracks a plan: its interpolation and gain term against the formula evaluated
// here, the time it gets through a decorator and the simulator, and the loop that reproduces an
// open-loop optimum on the nominal plant.
#include <memory>

#include <gtest/gtest.h>

#include "kfb/errors.hpp"
#include "kfb/feedback/box-limited-feedback-law.hpp"
#include "kfb/feedback/closed-loop.hpp"
#include "kfb/feedback/plan-tracking-law.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/ocp/lqr.hpp"
#include "kfb/ocp/open-loop-solver.hpp"
#include "kfb_test/expect-error.hpp"

namespace {

using kfb::PlanTrackingLaw;

struct SmallPlan {
  Eigen::VectorXd t = (Eigen::VectorXd(3) << 0.0, 0.5, 2.0).finished();
  Eigen::MatrixXd x = Eigen::MatrixXd::Random(4, 3), u = Eigen::MatrixXd::Random(2, 3),
                  gain = Eigen::MatrixXd::Random(2, 4);
};

Eigen::VectorXd controlAt(const PlanTrackingLaw& law, double t, const Eigen::VectorXd& x) {
  auto workspace = law.makeWorkspace();
  Eigen::VectorXd u(law.controlDim());
  law.evaluateAt(t, x, u, workspace);
  return u;
}

TEST(PlanTrackingLaw, IsThePlansControlPlusTheGainOnTheDeviationInterpolatedLinearly) {
  const SmallPlan p;
  const PlanTrackingLaw law(p.t, p.x, p.u, p.gain);
  const Eigen::VectorXd x = Eigen::VectorXd::Random(4);
  // On the grid points, between them (t = 1.25 is halfway through [0.5, 2]), and clamped outside.
  for (int i = 0; i < 3; ++i)
    EXPECT_LE((controlAt(law, p.t(i), x) - (p.u.col(i) - p.gain * (x - p.x.col(i)))).norm(), 1e-14);
  const Eigen::VectorXd xm = 0.5 * (p.x.col(1) + p.x.col(2)), um = 0.5 * (p.u.col(1) + p.u.col(2));
  EXPECT_LE((controlAt(law, 1.25, x) - (um - p.gain * (x - xm))).norm(), 1e-14);
  EXPECT_LE((controlAt(law, -1.0, x) - controlAt(law, 0.0, x)).norm(), 1e-15);
  EXPECT_LE((controlAt(law, 7.0, x) - controlAt(law, 2.0, x)).norm(), 1e-15);
  // On the plan there is no correction; evaluate() without a time is the law at the first time.
  EXPECT_LE((controlAt(law, 0.5, p.x.col(1)) - p.u.col(1)).norm(), 1e-15);
  EXPECT_LE((law.control(x) - controlAt(law, 0.0, x)).norm(), 1e-15);
  Eigen::MatrixXd j(2, 4);
  auto workspace = law.makeWorkspace();
  ASSERT_TRUE(law.jacobian(x, j, workspace));
  EXPECT_EQ(j, -p.gain);
}

TEST(PlanTrackingLaw, KeepsItsTimeInsideABoxLimit) {
  const SmallPlan p;
  const auto law = std::make_shared<const PlanTrackingLaw>(p.t, p.x, p.u, p.gain);
  const kfb::BoxLimitedFeedbackLaw limited(law, Eigen::Vector2d::Constant(-0.2),
                                           Eigen::Vector2d::Constant(0.2));
  auto workspace = limited.makeWorkspace();
  Eigen::VectorXd u(2);
  limited.evaluateAt(1.25, p.x.col(0), u, workspace);
  EXPECT_EQ(u, controlAt(*law, 1.25, p.x.col(0)).cwiseMax(-0.2).cwiseMin(0.2));
}

TEST(PlanTrackingLaw, RefusesAPlanWhoseSizesOrTimesDoNotFit) {
  const SmallPlan p;
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] { PlanTrackingLaw(p.t, p.x.leftCols(2), p.u, p.gain); }, {"x has 2", "columns"}));
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] { PlanTrackingLaw(p.t, p.x, p.u, p.gain.transpose()); }, {"gain", "2 × 4"}));
  const Eigen::VectorXd back = (Eigen::VectorXd(3) << 0.0, 0.5, 0.5).finished();
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] { PlanTrackingLaw(back, p.x, p.u, p.gain); }, {"increase strictly", "t[2]"}));
  Eigen::MatrixXd nan_u = p.u;
  nan_u(1, 1) = std::nan("");
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] { PlanTrackingLaw(p.t, p.x, nan_u, p.gain); }, {"plan tracking law: u"}));
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] { PlanTrackingLaw(Eigen::VectorXd(0), p.x.leftCols(0), p.u.leftCols(0), p.gain); },
      {"empty"}));
}

// The closed loop of the law that tracks the open-loop optimum from x0 (on a grid of 0.001) is
// that optimum: the states and the cost agree to the interpolation's and the integrator's
// accuracy, with the obstacle.
TEST(PlanTrackingLaw, ReproducesTheOpenLoopOptimumOnTheNominalPlant) {
  const kfb::GstModel model;
  const kfb::DescriptorOcp ocp = kfb::makeGstOcp(model);
  kfb::OpenLoopOptions options;
  options.output_step = 0.001;
  const Eigen::VectorXd x0 = model.startState(8, 4, 0, 0);
  const auto plan = kfb::OpenLoopSolver(ocp, options).solve(x0);
  ASSERT_TRUE(plan.converged()) << plan.message;
  const PlanTrackingLaw law(plan.t, plan.x, plan.u, kfb::Lqr(ocp).gain());
  const auto loop = kfb::ClosedLoopSimulator(ocp).simulate(law, x0);
  double worst = 0;
  for (Eigen::Index k = 0; k < loop.t.size(); ++k)
    worst = std::max(worst, (loop.x.col(k) - plan.x.col(10 * k)).norm());
  EXPECT_LE(worst, 1e-4 * x0.norm());
  EXPECT_NEAR(loop.cost, plan.cost, 1e-4 * plan.cost);
  EXPECT_NEAR(loop.max_penetration, plan.max_penetration, 1e-3);
}

}  // namespace
