// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/ocp/bound-constraints.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "kfb/errors.hpp"
#include "kfb/ocp/exponential-penalty.hpp"
#include "kfb_test/eigen-matchers.hpp"
#include "kfb_test/expect-error.hpp"
#include "kfb_test/finite-difference.hpp"

namespace {

using kfb::BoundConstraints;

// x1 ≤ 0.5 (a wall), x3 ≥ −1 (a lower limit) and x1 ≥ −2 on the same entry as the wall.
BoundConstraints walls() {
  return BoundConstraints(4, {{1, 0.5, true}, {3, -1.0, false}, {1, -2.0, false}});
}

TEST(BoundConstraints, ValuesAreSignedDistancesToTheBounds) {
  const BoundConstraints c = walls();
  ASSERT_EQ(c.numConstraints(), 3);
  ASSERT_EQ(c.localDim(), 1);
  const Eigen::Vector4d x(7, 0.75, 7, -3);
  Eigen::Vector3d values;
  c.values(x, values);
  EXPECT_EIGEN_NEAR(values, Eigen::Vector3d(0.25, 2.0, -2.75), 1e-15);
  EXPECT_DOUBLE_EQ(c.maxConstraint(x), 2.0);
  EXPECT_TRUE(std::isinf(c.supremum()));
}

TEST(BoundConstraints, JacobianMatchesFiniteDifferences) {
  const BoundConstraints c = walls();
  const Eigen::Vector4d x(0.3, -0.2, 1.1, 0.4);
  auto values = [&](const Eigen::VectorXd& y) {
    Eigen::VectorXd v(c.numConstraints());
    c.values(y, v);
    return v;
  };
  EXPECT_EIGEN_NEAR(Eigen::MatrixXd(c.jacobian(x)),
                    kfb_test::numericJacobian(values, Eigen::VectorXd(x)), 1e-9);
}

TEST(BoundConstraints, PenaltyDerivativesMatchFiniteDifferences) {
  // Π of constraints that share an entry (x1 has two bounds): the blocks must add up.
  const kfb::ExponentialPenalty penalty(walls(), 3.0);
  const Eigen::VectorXd x = Eigen::Vector4d(0.3, 0.4, 1.1, -0.8);
  auto value = [&](const Eigen::VectorXd& y) { return penalty.value(y); };
  auto gradient = [&](const Eigen::VectorXd& y) {
    Eigen::VectorXd g(y.size());
    penalty.gradient(y, g);
    return g;
  };
  const Eigen::VectorXd g = gradient(x);
  EXPECT_GT(g.norm(), 1e-2) << "test point must feel the penalty";
  EXPECT_EIGEN_NEAR(g, kfb_test::numericGradient(value, x, 1e-6), 1e-6 * g.norm());
  const Eigen::MatrixXd h = Eigen::MatrixXd(penalty.hessian(x));
  EXPECT_EIGEN_NEAR(h, kfb_test::numericJacobian(gradient, x, 1e-6), 1e-5 * h.norm());
  // Π = Σ e^{βC}/√β exactly, by hand.
  const double expected =
      (std::exp(3.0 * (0.4 - 0.5)) + std::exp(3.0 * (-1.0 + 0.8)) + std::exp(3.0 * (-2.0 - 0.4))) /
      std::sqrt(3.0);
  EXPECT_NEAR(penalty.value(x), expected, 1e-15);
}

TEST(BoundConstraints, FeasibilityCheckNamesTheViolatedBound) {
  const BoundConstraints c = walls();
  EXPECT_NO_THROW(c.requireFeasible("x0", Eigen::Vector4d(0, 0.5, 0, -1)));  // on the bounds
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] { c.requireFeasible("x0", Eigen::Vector4d(0, 0.75, 0, 0)); },
      {"x0", "state entry 1", "upper bound 0.5"}));
}

TEST(BoundConstraints, RejectsBadBounds) {
  EXPECT_THROW(BoundConstraints(4, {{4, 0.0, true}}), kfb::InvalidArgument);
  EXPECT_THROW(BoundConstraints(4, {{-1, 0.0, true}}), kfb::InvalidArgument);
  EXPECT_THROW(BoundConstraints(4, {{0, NAN, true}}), kfb::InvalidArgument);
  EXPECT_THROW(kfb::ExponentialPenalty(walls(), 0.0), kfb::InvalidArgument);
  Eigen::VectorXd values(3);
  EXPECT_THROW(walls().values(Eigen::VectorXd::Zero(5), values), kfb::InvalidArgument);
}

}  // namespace
