// SPDX-License-Identifier: BSD-3-Clause
// EXPECT_EIGEN_NEAR(a, b, tol): sizes first, then max |a − b| ≤ tol, reporting the worst entry.
#ifndef KFB_TEST_EIGEN_MATCHERS_HPP_
#define KFB_TEST_EIGEN_MATCHERS_HPP_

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
  if (a.size() == 0) return ::testing::AssertionSuccess();
  Eigen::Index i = 0, j = 0;
  const double err =
      (a.template cast<double>() - b.template cast<double>()).cwiseAbs().maxCoeff(&i, &j);
  if (err <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "max |" << a_expr << " − " << b_expr << "| = " << err << " > " << tol << " at (" << i
         << ", " << j << "): " << a(i, j) << " vs " << b(i, j);
}

}  // namespace kfb_test

#define EXPECT_EIGEN_NEAR(a, b, tol) EXPECT_PRED_FORMAT3(::kfb_test::eigenNear, a, b, tol)
#define ASSERT_EIGEN_NEAR(a, b, tol) ASSERT_PRED_FORMAT3(::kfb_test::eigenNear, a, b, tol)

#endif  // KFB_TEST_EIGEN_MATCHERS_HPP_
