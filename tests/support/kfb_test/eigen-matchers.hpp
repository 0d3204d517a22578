// SPDX-License-Identifier: BSD-3-Clause
// EXPECT_EIGEN_NEAR(a, b, tol): sizes first, then max |a − b| ≤ tol, reporting the worst entry.
// A non-finite difference (NaN or ±Inf in either operand, anywhere) fails: Eigen's maxCoeff
// skips NaN entries, so the scan is written out here.
#ifndef KFB_TEST_EIGEN_MATCHERS_HPP_
#define KFB_TEST_EIGEN_MATCHERS_HPP_

#include <cmath>
#include <sstream>

#include <gtest/gtest.h>
#include <Eigen/Core>

namespace kfb_test {

template <typename A, typename B>
::testing::AssertionResult eigenNear(const char* a_expr,
                                     const char* b_expr,
                                     const char*,
                                     const Eigen::MatrixBase<A>& a,
                                     const Eigen::MatrixBase<B>& b,
                                     double tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    return ::testing::AssertionFailure()
           << a_expr << " is " << a.rows() << " × " << a.cols() << " but " << b_expr << " is "
           << b.rows() << " × " << b.cols();
  const Eigen::MatrixXd diff = a.template cast<double>() - b.template cast<double>();
  Eigen::Index wi = 0, wj = 0;
  double worst = 0;
  for (Eigen::Index j = 0; j < diff.cols(); ++j)
    for (Eigen::Index i = 0; i < diff.rows(); ++i) {
      const double d = std::abs(diff(i, j));
      if (!std::isfinite(d))
        return ::testing::AssertionFailure()
               << a_expr << " − " << b_expr << " is not finite at (" << i << ", " << j
               << "): " << a(i, j) << " vs " << b(i, j);
      if (d > worst) worst = d, wi = i, wj = j;
    }
  if (worst <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "max |" << a_expr << " − " << b_expr << "| = " << worst << " > " << tol << " at (" << wi
         << ", " << wj << "): " << a(wi, wj) << " vs " << b(wi, wj);
}

}  // namespace kfb_test

#define EXPECT_EIGEN_NEAR(a, b, tol) EXPECT_PRED_FORMAT3(::kfb_test::eigenNear, a, b, tol)
#define ASSERT_EIGEN_NEAR(a, b, tol) ASSERT_PRED_FORMAT3(::kfb_test::eigenNear, a, b, tol)

#endif  // KFB_TEST_EIGEN_MATCHERS_HPP_
