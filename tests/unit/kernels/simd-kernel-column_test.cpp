// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/kernels/simd-kernel-column.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include "kfb/kernels/kernel.hpp"

namespace {

using kfb::KernelType;

// Distance in units in the last place between two positive finite doubles.
std::int64_t ulpDistance(double a, double b) {
  std::int64_t ia, ib;
  std::memcpy(&ia, &a, sizeof a);
  std::memcpy(&ib, &b, sizeof b);
  return ia > ib ? ia - ib : ib - ia;
}

#define KFB_SKIP_WITHOUT_AVX2()                    \
  if (!kfb::internal::simdKernelColumnAvailable()) \
  GTEST_SKIP() << "this CPU has no AVX2/FMA: the kernel column takes the Eigen path"

TEST(SimdKernelColumn, ExpIsWithinTwoUlpOfTheLibmValueOnItsWholeRange) {
  KFB_SKIP_WITHOUT_AVX2();
  // Dense over [−708, 0], plus the ends, tiny arguments and the bit patterns around them.
  std::vector<double> t;
  for (int i = 0; i <= 2000000; ++i) t.push_back(-708.0 * i / 2000000.0);
  for (double v : {-0.0, -1e-300, -4.9e-324, -1e-17, -0.34657359027997264, -0.3465735902799727,
                   -707.999999, -708.0})
    t.push_back(v);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uniform(-708.0, 0.0);
  for (int i = 0; i < 100000; ++i) t.push_back(uniform(rng));
  std::vector<double> e(t.size());
  ASSERT_TRUE(kfb::internal::simdExpNonPositive(t.data(), std::ptrdiff_t(t.size()), e.data()));
  std::int64_t worst = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const std::int64_t d = ulpDistance(e[i], std::exp(t[i]));
    if (d > worst) worst = d;
    ASSERT_LE(d, 2) << "exp(" << t[i] << ") = " << e[i] << ", libm " << std::exp(t[i]);
  }
  RecordProperty("worst_ulp", int(worst));
}

TEST(SimdKernelColumn, ExpFlushesBelowTheNormalRangeAndKeepsNaN) {
  KFB_SKIP_WITHOUT_AVX2();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> t = {-708.5, -745.0, -1e6, -std::numeric_limits<double>::infinity(),
                                 nan};
  std::vector<double> e(t.size(), 1.0);
  ASSERT_TRUE(kfb::internal::simdExpNonPositive(t.data(), std::ptrdiff_t(t.size()), e.data()));
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(e[i], 0.0) << t[i];
    EXPECT_LT(std::exp(t[i]), std::numeric_limits<double>::min());  // what was flushed
  }
  EXPECT_TRUE(std::isnan(e[4]));
}

// Reference: each value from its definition, ‖x − y‖² computed directly and libm's exp.
double referenceKernel(KernelType type,
                       double gamma,
                       const Eigen::VectorXd& x,
                       const Eigen::VectorXd& y) {
  const double inner = x.dot(y);
  if (type == KernelType::kLinear) return inner;
  const double radial = std::exp(-gamma * (x - y).squaredNorm());
  return type == KernelType::kGaussian ? radial : inner * radial;
}

TEST(SimdKernelColumn, EveryRowCountAndStrideMatchesTheDefinition) {
  KFB_SKIP_WITHOUT_AVX2();
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  for (const auto type :
       {KernelType::kLinear, KernelType::kGaussian, KernelType::kLinearGaussian}) {
    // 0 … 37 rows: empty, the masked tail alone, whole blocks of 16 and every tail after them.
    for (std::ptrdiff_t rows = 0; rows <= 37; ++rows) {
      const std::ptrdiff_t dim = 1 + rows % 9, stride = rows + 3;  // a block of a larger matrix
      Eigen::MatrixXd storage(stride, dim);
      for (Eigen::Index k = 0; k < storage.size(); ++k) storage.data()[k] = normal(rng);
      const auto x = storage.topRows(rows);
      const Eigen::VectorXd norms = x.rowwise().squaredNorm();
      Eigen::VectorXd y(dim);
      for (auto& v : y) v = normal(rng);
      // One sentinel past the end: the masked tail must not write there.
      Eigen::VectorXd out = Eigen::VectorXd::Constant(rows + 1, -7.0);
      ASSERT_TRUE(kfb::internal::simdKernelColumn(type, 0.3, x.data(), rows, stride, dim,
                                                  norms.data(), y.data(), out.data()));
      for (std::ptrdiff_t i = 0; i < rows; ++i) {
        const double expected = referenceKernel(type, 0.3, x.row(i).transpose(), y);
        EXPECT_NEAR(out[i], expected, 1e-14 * (1 + std::abs(x.row(i).dot(y))))
            << "rows " << rows << " i " << i;
      }
      EXPECT_EQ(out[rows], -7.0) << "wrote past the end, rows " << rows;
    }
  }
}

TEST(SimdKernelColumn, PointOnACentreGivesTheExactRadialFactorOne) {
  KFB_SKIP_WITHOUT_AVX2();
  // ‖x‖² + ‖y‖² − 2⟨x, y⟩ may round below 0 for x = y: it is clamped, so k = ⟨x, x⟩·1.
  Eigen::MatrixXd x(1, 3);
  x << 1e3, -2e3 / 3, 0.1;
  const Eigen::VectorXd y = x.row(0).transpose();
  const Eigen::VectorXd norms = x.rowwise().squaredNorm();
  double out = 0;
  ASSERT_TRUE(kfb::internal::simdKernelColumn(KernelType::kGaussian, 50.0, x.data(), 1, 1, 3,
                                              norms.data(), y.data(), &out));
  EXPECT_GT(out, 1.0 - 1e-9);
  EXPECT_LE(out, 1.0);
}

TEST(SimdKernelColumn, NaNInThePointReachesEveryValue) {
  KFB_SKIP_WITHOUT_AVX2();
  // Not Eigen's Random(): it draws from std::rand, whose state other tests' data depend on.
  Eigen::MatrixXd x(21, 4);
  for (Eigen::Index k = 0; k < x.size(); ++k) x.data()[k] = 0.1 * double(k % 13) - 0.6;
  const Eigen::VectorXd norms = x.rowwise().squaredNorm();
  Eigen::VectorXd y(4);
  y << 0.3, -0.2, 0.0, 0.5;
  y[2] = std::numeric_limits<double>::quiet_NaN();
  for (const auto type :
       {KernelType::kLinear, KernelType::kGaussian, KernelType::kLinearGaussian}) {
    Eigen::VectorXd out = Eigen::VectorXd::Zero(21);
    ASSERT_TRUE(kfb::internal::simdKernelColumn(type, 0.5, x.data(), 21, 21, 4, norms.data(),
                                                y.data(), out.data()));
    EXPECT_TRUE(out.array().isNaN().all());
  }
}

TEST(SimdKernelColumn, KernelColumnEqualsTheKernelMatrixOnTheFeedbackShapes) {
  // Through the public API, with or without AVX2: 590 centres in 36 dimensions, as the GST law.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 3.0);
  Eigen::MatrixXd c(590, 36);
  for (Eigen::Index k = 0; k < c.size(); ++k) c.data()[k] = normal(rng);
  Eigen::MatrixXd y(1, 36);
  for (Eigen::Index k = 0; k < 36; ++k) y(0, k) = c(17, k) + 0.1 * normal(rng);
  const kfb::Kernel kernel = kfb::Kernel::linearGaussian(0.1);
  Eigen::VectorXd column(590);
  kernel.column(c, c.rowwise().squaredNorm(), y.row(0).transpose(), column);
  for (Eigen::Index i = 0; i < 590; ++i)
    EXPECT_NEAR(column[i], kernel(c.row(i).transpose(), y.row(0).transpose()),
                1e-13 * (1 + std::abs(c.row(i).dot(y.row(0)))));
  EXPECT_GT(std::abs(column[17]), 1e-3);  // the near centre is seen, not flushed
}

}  // namespace
