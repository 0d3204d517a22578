// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/feedback/projected-feedback-law.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "kfb/errors.hpp"
#include "kfb/feedback/closed-loop.hpp"
#include "kfb/feedback/lqr-feedback-law.hpp"
#include "kfb/feedback/plan-tracking-law.hpp"
#include "kfb/feedback/surrogate-feedback-law.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/ocp/lqr.hpp"
#include "kfb/ocp/reduced-gst-ocp.hpp"
#include "kfb_test/eigen-matchers.hpp"

namespace {

// The obstacle-free GST problem: the plant the reduced laws are judged on.
kfb::DescriptorOcp obstacleFree(const kfb::GstModel& model) {
  const kfb::DescriptorOcp ocp = kfb::makeGstOcp(model);
  return kfb::DescriptorOcp(ocp.E(), ocp.A(), ocp.D(), ocp.Q(), ocp.R(), ocp.horizon());
}

// Every mode kept: the reduced LQR law, projected, is the full LQR law (and its Jacobian −G).
TEST(ProjectedFeedbackLaw, EveryModeKeptGivesTheFullLqrLaw) {
  const kfb::GstModel model;
  const auto cb = kfb::reduceGstModel(model, model.numReducedDofs() - 2);
  const kfb::LqrFeedbackLaw reduced(kfb::Lqr(kfb::makeReducedGstOcp(model, cb)));
  const kfb::ProjectedFeedbackLaw law(reduced, cb.projector(), 2);
  const kfb::LqrFeedbackLaw full{kfb::Lqr(model)};
  ASSERT_EQ(law.stateDim(), model.stateDim());
  auto workspace = law.makeWorkspace();
  for (int k = 0; k < 3; ++k) {
    const Eigen::VectorXd x = Eigen::VectorXd::Random(model.stateDim());
    const Eigen::VectorXd expected = full.control(x);
    Eigen::VectorXd u(2);
    law.evaluate(x, u, workspace);
    EXPECT_EIGEN_NEAR(u, expected, 1e-8 * expected.norm());
  }
  Eigen::MatrixXd du_dx(2, model.stateDim());
  ASSERT_TRUE(law.jacobian(Eigen::VectorXd::Zero(model.stateDim()), du_dx, workspace));
  EXPECT_EIGEN_NEAR(du_dx, -full.gain(), 1e-8 * full.gain().norm());
}

// Six modes, the full-order plant: the loop under the projected reduced law costs what the full
// LQR law's loop costs, to 1e-3, and reaches the target.
TEST(ProjectedFeedbackLaw, AReducedLawClosesTheLoopAroundTheFullPlant) {
  const kfb::GstModel model;
  const auto cb = kfb::reduceGstModel(model, 6);
  const kfb::LqrFeedbackLaw reduced(kfb::Lqr(kfb::makeReducedGstOcp(model, cb)));
  const kfb::ProjectedFeedbackLaw law(reduced, cb.projector(), 2);
  const kfb::LqrFeedbackLaw full{kfb::Lqr(model)};
  const kfb::ClosedLoopSimulator plant(obstacleFree(model));
  const Eigen::VectorXd x0 = model.startState(8, 4, 0, -10);
  const auto with_reduced = plant.simulate(law, x0);
  const auto with_full = plant.simulate(full, x0);
  EXPECT_NEAR(with_reduced.cost, with_full.cost, 1e-3 * with_full.cost);
  EXPECT_GE(with_reduced.cost, with_full.cost * (1 - 1e-6));  // the full LQR law is optimal
  EXPECT_LT(with_reduced.x.col(with_reduced.x.cols() - 1).norm(), 1e-2 * x0.norm());
}

// The surrogate law keeps its own buffers in the workspace (its last one too): projected, it
// gives what it gives on the projected state, call after call.
TEST(ProjectedFeedbackLaw, ASurrogateLawOnTheReducedStateIsEvaluatedAsIs) {
  const kfb::GstModel model;
  const auto cb = kfb::reduceGstModel(model, 8);
  const kfb::DescriptorOcp reduced_ocp = kfb::makeReducedGstOcp(model, cb);
  const int r = static_cast<int>(reduced_ocp.stateDim());
  kfb::MultiStageSurrogate s(r, r);
  s.addStage(kfb::KernelExpansion(kfb::Kernel::linearGaussian(0.03), Eigen::MatrixXd::Random(30, r),
                                  Eigen::MatrixXd::Random(30, r)));
  const kfb::SurrogateFeedbackLaw reduced(s, reduced_ocp);
  const kfb::ProjectedFeedbackLaw law(reduced, cb.projector(), 2);
  auto workspace = law.makeWorkspace();
  for (int k = 0; k < 3; ++k) {
    const Eigen::VectorXd x = model.startState(8 - k, 4, k, -2);
    Eigen::VectorXd u(2);
    law.evaluate(x, u, workspace);
    EXPECT_EIGEN_NEAR(u, reduced.control(cb.projectState(x)), 1e-12 * u.norm());
  }
}

// A time-varying reduced law keeps its time through the projection: a plan's tracking law
// u = u*(t) − G (z − z*(t)) on z = W x, at two times where the plan differs.
TEST(ProjectedFeedbackLaw, ATimeVaryingReducedLawIsEvaluatedAtTheLoopsTime) {
  const kfb::GstModel model;
  const auto cb = kfb::reduceGstModel(model, 4);
  const Eigen::Index r = 2 * cb.reducedDim();
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(3, 0, 2);
  const Eigen::MatrixXd plan_x = Eigen::MatrixXd::Random(r, 3),
                        plan_u = Eigen::MatrixXd::Random(2, 3);
  const Eigen::MatrixXd gain = Eigen::MatrixXd::Random(2, r);
  const kfb::PlanTrackingLaw reduced(t, plan_x, plan_u, gain);
  const kfb::ProjectedFeedbackLaw law(reduced, cb.projector(), 2);
  auto workspace = law.makeWorkspace();
  const Eigen::VectorXd x = model.startState(8, 4, 1, -2);
  for (const double time : {0.0, 2.0}) {
    const Eigen::Index k = time > 0 ? 2 : 0;  // the plan's node at `time`
    const Eigen::VectorXd expected = plan_u.col(k) - gain * (cb.projectState(x) - plan_x.col(k));
    Eigen::VectorXd u(2);
    law.evaluateAt(time, x, u, workspace);
    EXPECT_EIGEN_NEAR(u, expected, 1e-10 * expected.norm()) << "t = " << time;
  }
}

TEST(ProjectedFeedbackLaw, AProjectorOfAnotherSizeIsRefused) {
  const kfb::GstModel model;
  const auto cb = kfb::reduceGstModel(model, 4);
  const kfb::LqrFeedbackLaw reduced(kfb::Lqr(kfb::makeReducedGstOcp(model, cb)));
  EXPECT_THROW(kfb::ProjectedFeedbackLaw(reduced, Eigen::MatrixXd::Zero(3, model.stateDim())),
               kfb::InvalidArgument);
  EXPECT_THROW(kfb::ProjectedFeedbackLaw(reduced, cb.projector(), 0), kfb::InvalidArgument);
  EXPECT_THROW(kfb::ProjectedFeedbackLaw(reduced, cb.projector(), 3), kfb::InvalidArgument);
}

}  // namespace
