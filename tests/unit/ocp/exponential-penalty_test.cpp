// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/ocp/exponential-penalty.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "kfb/errors.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb_test/eigen-matchers.hpp"
#include "kfb_test/finite-difference.hpp"

namespace {

using kfb::ExponentialPenalty;

TEST(ExponentialPenalty, ValueIsTheSumOfExponentials) {
  // One node at the centre of the ball: C = r², Π = e^{β r²}/√β.
  const Eigen::Matrix2Xd positions = Eigen::Matrix2Xd::Zero(2, 1);
  const ExponentialPenalty penalty(kfb::BallObstacle({0, 0}, 0.5, positions, {0}, 2), 4.0);
  EXPECT_NEAR(penalty.value(Eigen::Vector2d::Zero()), std::exp(4.0 * 0.25) / 2.0, 1e-14);
  // Far outside, the penalty decays exponentially.
  EXPECT_LT(penalty.value(Eigen::Vector2d(3, 0)), 1e-14);
}

TEST(ExponentialPenalty, GradientAndHessianMatchFiniteDifferences) {
  const kfb::GstModel model;
  // Test points just inside the ball's boundary, where the penalty is neither flat nor huge:
  // the lower-left node above the ball, and (body obstacle, whose clamped nodes share the gripper
  // dofs) the clamped top-right node at the ball's left-most point.
  for (const bool body : {false, true}) {
    const ExponentialPenalty penalty(
        body ? kfb::makeGstBodyObstacle(model) : kfb::makeGstObstacle(model), 10.0);
    Eigen::VectorXd x =
        body ? model.startState(0.05, -3.5, 0, 0) : model.startState(5.0, 0.45, 0, 0);
    x.head(model.numReducedDofs()) += 0.05 * Eigen::VectorXd::Random(model.numReducedDofs());
    auto value = [&](const Eigen::VectorXd& y) { return penalty.value(y); };
    auto gradient = [&](const Eigen::VectorXd& y) {
      Eigen::VectorXd g(y.size());
      penalty.gradient(y, g);
      return g;
    };
    const Eigen::VectorXd g = gradient(x);
    const Eigen::VectorXd g_fd = kfb_test::numericGradient(value, x, 1e-6);
    EXPECT_GT(g.norm(), 1e-3) << "test point must feel the penalty";
    EXPECT_EIGEN_NEAR(g, g_fd, 1e-6 * std::max(1.0, g.norm()));
    const Eigen::MatrixXd h = Eigen::MatrixXd(penalty.hessian(x));
    const Eigen::MatrixXd h_fd = kfb_test::numericJacobian(gradient, x, 1e-6);
    EXPECT_EIGEN_NEAR(h, h_fd, 1e-5 * std::max(1.0, h.norm()));
    EXPECT_EIGEN_NEAR(h, h.transpose(), 1e-14 * h.norm());
  }
}

TEST(ExponentialPenalty, RejectsBetaOutOfRange) {
  const kfb::GstModel model;
  EXPECT_THROW(ExponentialPenalty(kfb::makeGstObstacle(model), 0.0), kfb::InvalidArgument);
  EXPECT_THROW(ExponentialPenalty(kfb::makeGstObstacle(model), NAN), kfb::InvalidArgument);
  try {
    ExponentialPenalty(kfb::makeGstObstacle(model), 100.0);  // β r² = 400 > 300
    FAIL() << "no exception";
  } catch (const kfb::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("obstacle.beta"), std::string::npos) << e.what();
  }
}

}  // namespace
