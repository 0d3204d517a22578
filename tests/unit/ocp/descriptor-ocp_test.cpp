// SPDX-License-Identifier: BSD-3-Clause
// The descriptor OCP: the GST benchmark's problem as makeGstOcp() builds it, bad input, and a
// problem that is not the GST (one mass on a spring, one control, no constraints) solved three
// ways — the Riccati value x0ᵀPx0, the maximum principle's open loop over a long horizon, and
// the closed loop under the LQR law — which must agree.
#include "kfb/ocp/descriptor-ocp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "kfb/errors.hpp"
#include "kfb/feedback/closed-loop.hpp"
#include "kfb/feedback/lqr-feedback-law.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/ocp/lqr.hpp"
#include "kfb/ocp/open-loop-solver.hpp"
#include "kfb_test/eigen-matchers.hpp"

namespace {

using Sparse = kfb::DescriptorOcp::SparseMatrixXs;

Sparse sparse(const Eigen::MatrixXd& m) { return m.sparseView(); }

TEST(GstOcp, HasTheBenchmarksCostWeightsHorizonAndPenalty) {
  const kfb::GstModel model;
  const kfb::DescriptorOcp ocp = kfb::makeGstOcp(model);
  const int nq = model.numReducedDofs();
  EXPECT_EQ(ocp.stateDim(), 2 * nq);
  EXPECT_EQ(ocp.controlDim(), 2);
  EXPECT_EIGEN_NEAR(Eigen::MatrixXd(ocp.Q()).diagonal(), Eigen::VectorXd::Ones(2 * nq), 0);
  EXPECT_EIGEN_NEAR(Eigen::MatrixXd(ocp.Q()), Eigen::MatrixXd::Identity(2 * nq, 2 * nq), 0);
  EXPECT_EIGEN_NEAR(ocp.R(), (0.1 * Eigen::Matrix2d::Identity()), 1e-16);
  EXPECT_EQ(ocp.horizon(), 22);
  ASSERT_TRUE(ocp.hasConstraints());
  EXPECT_EQ(ocp.penalty().beta(), 10);
  EXPECT_EQ(ocp.constraints().numConstraints(), model.numFreeNodes());
  EXPECT_EIGEN_NEAR(Eigen::MatrixXd(ocp.E()), Eigen::MatrixXd(model.E()), 0);
  EXPECT_EIGEN_NEAR(Eigen::MatrixXd(ocp.A()), Eigen::MatrixXd(model.A()), 0);
  EXPECT_EIGEN_NEAR(Eigen::MatrixXd(ocp.D()), Eigen::MatrixXd(model.D()), 0);
  // The start x0,3 is outside the ball; a rigid shift of a watched node onto its centre is not.
  EXPECT_LT(ocp.maxConstraint(model.startState(8, 4, 0, -10)), 0);
  const kfb::BallObstacle ball = kfb::makeGstObstacle(model);
  const Eigen::Vector2d shift = ball.center() - ball.referencePositions().col(0);
  const Eigen::VectorXd inside = model.startState(shift(0), shift(1), 0, 0);
  EXPECT_NEAR(ocp.maxConstraint(inside), ball.radius() * ball.radius(), 1e-12);
  EXPECT_THROW(ocp.requireFeasible("x0", inside), kfb::InvalidArgument);
}

// m ẍ = −k x − c ẋ + u as E ẋ = A x + D u with x = (position, velocity).
struct Spring {
  double mass = 2, stiffness = 3, damping = 0.4, control_weight = 0.5;
  kfb::DescriptorOcp ocp(double horizon = 40) const {
    Eigen::Matrix2d e, a;
    e << 1, 0, 0, mass;
    a << 0, 1, -stiffness, -damping;
    return kfb::DescriptorOcp(sparse(e), sparse(a), sparse(Eigen::Vector2d(0, 1)),
                              sparse(Eigen::Matrix2d::Identity()),
                              control_weight * Eigen::MatrixXd::Identity(1, 1), horizon);
  }
};

TEST(DescriptorOcp, ASystemThatIsNotTheGstSolvedThreeWaysAgrees) {
  const kfb::DescriptorOcp ocp = Spring().ocp();
  EXPECT_FALSE(ocp.hasConstraints());
  EXPECT_EQ(ocp.maxConstraint(Eigen::Vector2d(1, 0)), -INFINITY);
  const Eigen::Vector2d x0(1.5, -0.5);

  const kfb::Lqr lqr(ocp);
  const double value = lqr.value(x0);

  kfb::OpenLoopOptions options;  // with_obstacle (the default) is moot without constraints
  options.rel_tol = 1e-8;
  const auto open_loop = kfb::OpenLoopSolver(ocp, options).solve(x0);
  ASSERT_TRUE(open_loop.converged()) << open_loop.message;
  EXPECT_EQ(open_loop.u.rows(), 1);
  // The closed-loop poles have real parts ≤ −0.1, so over T = 40 the tail e^{−2·0.1·40}·v is
  // below 1e-3 relative; the optimal open loop follows the LQR trajectory until near T.
  EXPECT_NEAR(open_loop.cost, value, 1e-3 * value);
  EXPECT_LE(open_loop.cost, value * (1 + 1e-8));  // a finite horizon never costs more
  // p(0) = ∇v(x0) = 2Px0.
  EXPECT_EIGEN_NEAR(open_loop.p.col(0), lqr.valueGradient(x0), 1e-4 * x0.norm());

  kfb::ClosedLoopOptions cl;
  cl.rel_tol = 1e-10;
  cl.abs_tol = 1e-12;
  const auto closed = kfb::ClosedLoopSimulator(ocp, cl).simulate(kfb::LqrFeedbackLaw(lqr), x0);
  EXPECT_NEAR(closed.cost, value, 1e-3 * value);
  EXPECT_NEAR(closed.t(closed.t.size() - 1), ocp.horizon(), 1e-12);
}

TEST(DescriptorOcp, ATerminalCostIsKeptAcrossHorizonsAndABadOneIsRefused) {
  const kfb::DescriptorOcp ocp = kfb::makeGstOcp(kfb::GstModel());
  const Eigen::Index n = ocp.stateDim();
  EXPECT_FALSE(ocp.hasTerminalCost());
  const Eigen::MatrixXd s = 2 * Eigen::MatrixXd::Identity(n, n);
  const kfb::DescriptorOcp with = ocp.withTerminalCost(s).withHorizon(3);
  ASSERT_TRUE(with.hasTerminalCost());
  EXPECT_EQ(with.terminalCost(), s);
  EXPECT_EQ(with.horizon(), 3);
  auto refused = [&](const Eigen::MatrixXd& bad, const std::string& what) {
    try {
      (void)ocp.withTerminalCost(bad);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const kfb::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("terminal cost S"), std::string::npos) << e.what();
    }
  };
  refused(Eigen::MatrixXd::Identity(n - 1, n - 1), "wrong size");
  Eigen::MatrixXd skew = s;
  skew(0, 1) = 1;
  refused(skew, "not symmetric");
  refused(-s, "negative definite");
  Eigen::MatrixXd nan = s;
  nan(2, 2) = std::nan("");
  refused(nan, "not finite");
}

TEST(DescriptorOcp, RejectsMatricesThatDoNotFit) {
  const kfb::DescriptorOcp good = Spring().ocp();
  auto message = [&](const std::function<void()>& make) {
    try {
      make();
    } catch (const kfb::InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  const Sparse e = good.E(), a = good.A(), d = good.D(), q = good.Q();
  const Eigen::MatrixXd r = good.R();
  const Sparse wide = sparse(Eigen::MatrixXd::Ones(2, 3));
  const std::vector<std::pair<std::string, std::function<void()>>> cases = {
      {"A is 2 × 3", [&] { kfb::DescriptorOcp(e, wide, d, q, r, 1); }},
      {"D is 3 × 1", [&] { kfb::DescriptorOcp(e, a, sparse(Eigen::Vector3d(0, 0, 1)), q, r, 1); }},
      {"Q is 2 × 3", [&] { kfb::DescriptorOcp(e, a, d, wide, r, 1); }},
      {"R is 2 × 2", [&] { kfb::DescriptorOcp(e, a, d, q, Eigen::Matrix2d::Identity(), 1); }},
      {"R must be symmetric positive definite", [&] { kfb::DescriptorOcp(e, a, d, q, -r, 1); }},
      {"horizon = 0", [&] { kfb::DescriptorOcp(e, a, d, q, r, 0); }},
      {"A contains NaN",
       [&] {
         Sparse bad = a;
         bad.coeffRef(1, 0) = NAN;
         kfb::DescriptorOcp(e, bad, d, q, r, 1);
       }},
      {"the constraints watch a state of size 36",
       [&] { kfb::DescriptorOcp(e, a, d, q, r, 1, kfb::makeGstOcp(kfb::GstModel()).penalty()); }},
      {"no state constraints", [&] { good.penalty(); }},
  };
  for (const auto& [part, make] : cases) {
    const std::string what = message(make);
    EXPECT_NE(what.find(part), std::string::npos)
        << "expected '" << part << "' in '" << what << "'";
  }
}

}  // namespace
