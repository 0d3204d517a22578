// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/ocp/ball-obstacle.hpp"

#include <gtest/gtest.h>

#include "kfb/errors.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb_test/eigen-matchers.hpp"
#include "kfb_test/finite-difference.hpp"

namespace {

using kfb::BallObstacle;

TEST(BallObstacle, ConstraintValuesAreSignedSquaredDistances) {
  const kfb::GstModel model;
  const auto obstacle = kfb::makeGstObstacle(model);
  // At the target (x = 0) the lower-left corner (0, 0) is at distance √(25 + 2.25) from c_ob.
  Eigen::VectorXd c(obstacle.numConstraints());
  obstacle.values(Eigen::VectorXd::Zero(model.stateDim()), c);
  EXPECT_NEAR(c(0), 4.0 - (25.0 + 2.25), 1e-14);
  // Translate the body so that the lower-left node sits exactly at the centre: C = r² there.
  const Eigen::VectorXd x = model.startState(5.0, -1.5, 0, 0);
  obstacle.values(x, c);
  EXPECT_NEAR(c(0), 4.0, 1e-14);
  EXPECT_NEAR(obstacle.maxConstraint(x), 4.0, 1e-14);
  // Node 1 at reference (1, 0) is then 1 away from the centre.
  EXPECT_NEAR(c(1), 3.0, 1e-14);
}

TEST(BallObstacle, GradientJacobianAndHessianMatchFiniteDifferences) {
  const kfb::GstModel model;
  const auto obstacle =
      kfb::makeGstBodyObstacle(model);  // includes clamped nodes sharing gripper dofs
  Eigen::VectorXd x = Eigen::VectorXd::Random(model.stateDim());
  x.head(model.numReducedDofs()).array() += 3.0;
  auto c_of = [&](const Eigen::VectorXd& y) {
    Eigen::VectorXd c(obstacle.numConstraints());
    obstacle.values(y, c);
    return c;
  };
  const Eigen::MatrixXd jac_fd = kfb_test::numericJacobian(c_of, x);
  EXPECT_EIGEN_NEAR(Eigen::MatrixXd(obstacle.jacobian(x)), jac_fd, 1e-7);
  for (int i = 0; i < obstacle.numConstraints(); ++i) {
    const int dof = obstacle.positionDof(i);
    EXPECT_EIGEN_NEAR(obstacle.constraintGradient(x, i), jac_fd.row(i).segment<2>(dof).transpose(),
                      1e-7);
    // Hessian: differentiate the analytic gradient.
    auto grad_of = [&](const Eigen::VectorXd& y) {
      return Eigen::VectorXd(obstacle.constraintGradient(y, i));
    };
    const Eigen::MatrixXd h_fd = kfb_test::numericJacobian(grad_of, x).middleCols<2>(dof);
    EXPECT_EIGEN_NEAR(BallObstacle::constraintHessian(), h_fd, 1e-7);
  }
}

TEST(BallObstacle, RejectsBadGeometry) {
  const Eigen::Matrix2Xd positions = Eigen::Matrix2Xd::Zero(2, 1);
  EXPECT_THROW(BallObstacle({0, 0}, 0.0, positions, {0}, 4), kfb::InvalidArgument);
  EXPECT_THROW(BallObstacle({NAN, 0}, 1.0, positions, {0}, 4), kfb::InvalidArgument);
  EXPECT_THROW(BallObstacle({0, 0}, 1.0, positions, {3}, 4), kfb::InvalidArgument);
  EXPECT_THROW(BallObstacle({0, 0}, 1.0, positions, {0, 2}, 4), kfb::InvalidArgument);
  const BallObstacle ok({0, 0}, 1.0, positions, {0}, 4);
  Eigen::VectorXd c(1);
  EXPECT_THROW(ok.values(Eigen::VectorXd::Zero(5), c), kfb::InvalidArgument);
}

}  // namespace
