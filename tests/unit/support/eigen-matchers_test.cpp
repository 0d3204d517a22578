// SPDX-License-Identifier: BSD-3-Clause
// The test suite's own matcher: it must fail on what it is meant to catch, NaN and Inf anywhere
// included (Eigen's maxCoeff skips NaN unless it is the first entry).
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "kfb_test/eigen-matchers.hpp"

namespace {

bool near(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double tol) {
  return static_cast<bool>(kfb_test::eigenNear("a", "b", "tol", a, b, tol));
}

TEST(EigenNear, PassesWithinAndFailsBeyondTheTolerance) {
  const Eigen::MatrixXd a = Eigen::MatrixXd::Constant(3, 4, 1.0);
  Eigen::MatrixXd b = a;
  b(1, 2) += 1e-9;
  EXPECT_TRUE(near(a, b, 1e-8));
  EXPECT_FALSE(near(a, b, 1e-10));
  const ::testing::AssertionResult result = kfb_test::eigenNear("a", "b", "tol", a, b, 1e-10);
  const std::string message = result.message();
  EXPECT_NE(message.find("at (1, 2)"), std::string::npos) << message;
}

TEST(EigenNear, FailsOnNaNOrInfAnywhere) {
  const Eigen::MatrixXd a = Eigen::MatrixXd::Zero(4, 5);
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    for (Eigen::Index k : {Eigen::Index(0), Eigen::Index(7), Eigen::Index(19)}) {
      Eigen::MatrixXd b = a;
      b(k) = bad;  // first, middle and last entry
      EXPECT_FALSE(near(a, b, 1e300)) << "entry " << k << " = " << bad;
      EXPECT_FALSE(near(b, a, 1e300)) << "entry " << k << " = " << bad;
      EXPECT_FALSE(near(b, b, 1e300)) << "NaN/Inf on both sides, entry " << k;
    }
  }
}

TEST(EigenNear, FailsOnDifferentSizes) {
  EXPECT_FALSE(near(Eigen::MatrixXd::Zero(2, 3), Eigen::MatrixXd::Zero(3, 2), 1.0));
  EXPECT_TRUE(near(Eigen::MatrixXd(0, 3), Eigen::MatrixXd(0, 3), 0.0));
}

}  // namespace
