// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/kernels/kernel.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "kfb/errors.hpp"
#include "kfb_test/eigen-matchers.hpp"
#include "kfb_test/finite-difference.hpp"

namespace {

using kfb::Kernel;

TEST(Kernel, ValuesAgainstHandComputedFormulas) {
  Eigen::Vector2d x(1, 2), y(3, -1);
  // ⟨x, y⟩ = 3 − 2 = 1, ‖x − y‖² = 4 + 9 = 13.
  EXPECT_DOUBLE_EQ(Kernel::linear()(x, y), 1.0);
  EXPECT_DOUBLE_EQ(Kernel::gaussian(0.1)(x, y), std::exp(-1.3));
  EXPECT_DOUBLE_EQ(Kernel::linearGaussian(0.1)(x, y), std::exp(-1.3));
  const Eigen::Vector2d z(2, 0.5);  // ⟨x, z⟩ = 3, ‖x − z‖² = 1 + 2.25
  EXPECT_DOUBLE_EQ(Kernel::linearGaussian(0.03)(x, z), 3 * std::exp(-0.03 * 3.25));
}

TEST(Kernel, BatchMatrixColumnAndDiagonalAgreeWithPointwiseValues) {
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(7, 4), b = Eigen::MatrixXd::Random(5, 4);
  for (const Kernel& k : {Kernel::linear(), Kernel::gaussian(0.7), Kernel::linearGaussian(0.3)}) {
    const Eigen::MatrixXd kab = k.matrix(a, b);
    ASSERT_EQ(kab.rows(), 7);
    ASSERT_EQ(kab.cols(), 5);
    for (int i = 0; i < 7; ++i)
      for (int j = 0; j < 5; ++j)
        EXPECT_NEAR(kab(i, j), k(a.row(i).transpose(), b.row(j).transpose()), 1e-15)
            << k.describe();
    Eigen::VectorXd column(7);
    k.column(a, a.rowwise().squaredNorm(), b.row(2).transpose(), column);
    EXPECT_EIGEN_NEAR(column, kab.col(2), 1e-15);
    const Eigen::VectorXd diagonal = k.diagonal(a);
    for (int i = 0; i < 7; ++i)
      EXPECT_NEAR(diagonal(i), k(a.row(i).transpose(), a.row(i).transpose()), 1e-15);
  }
}

TEST(Kernel, GramMatricesAreSymmetricPositiveSemidefinite) {
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(30, 3);
  for (const Kernel& k : {Kernel::linear(), Kernel::gaussian(2.0), Kernel::linearGaussian(0.5)}) {
    const Eigen::MatrixXd g = k.matrix(a, a);
    EXPECT_EIGEN_NEAR(g, g.transpose(), 1e-15);
    const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(g).eigenvalues();
    EXPECT_GE(eig.minCoeff(), -1e-13 * eig.maxCoeff()) << k.describe();
  }
  // The linear Gram matrix of points in R³ has rank 3.
  const Eigen::VectorXd eig =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Kernel::linear().matrix(a, a)).eigenvalues();
  EXPECT_LT(std::abs(eig(26)), 1e-12 * eig.maxCoeff());
  EXPECT_GT(eig(27), 1e-3);
}

TEST(Kernel, EqualPointsStayAtMostOneForTheGaussianDespiteRounding) {
  // ‖x‖² + ‖x‖² − 2⟨x, x⟩ can round below 0; it is clipped, so exp never exceeds 1, and the
  // error at r = 0 is of the order γ·ε·‖x‖² (the documented loss for nearly equal points).
  const Eigen::MatrixXd a = 1e3 * Eigen::MatrixXd::Random(20, 6);
  const Eigen::MatrixXd g = Kernel::gaussian(5.0).matrix(a, a);
  EXPECT_LE(g.maxCoeff(), 1.0);
  for (int i = 0; i < 20; ++i)
    EXPECT_NEAR(g(i, i), 1.0, 5.0 * 16 * 2.2e-16 * a.row(i).squaredNorm());
}

TEST(Kernel, GradientMatchesFiniteDifferences) {
  const Eigen::VectorXd x = Eigen::VectorXd::Random(5), y = Eigen::VectorXd::Random(5);
  for (const Kernel& k : {Kernel::linear(), Kernel::gaussian(0.8), Kernel::linearGaussian(0.4)}) {
    const Eigen::VectorXd fd =
        kfb_test::numericGradient([&](const Eigen::VectorXd& z) { return k(z, y); }, x);
    EXPECT_EIGEN_NEAR(k.gradient(x, y), fd, 1e-9);
  }
}

TEST(Kernel, LinearGaussianVanishesAtTheOrigin) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(4), y = Eigen::VectorXd::Random(4);
  EXPECT_EQ(Kernel::linearGaussian(0.03)(zero, y), 0.0);
  EXPECT_EQ(Kernel::linearGaussian(0.03).diagonal(zero.transpose())(0), 0.0);
}

TEST(Kernel, BadInputIsRejectedWithTheParameterNamed) {
  for (double gamma : {0.0, -1.0, std::nan(""), double(INFINITY)}) {
    try {
      (void)Kernel::gaussian(gamma);
      FAIL() << "gamma = " << gamma << " accepted";
    } catch (const kfb::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("gamma"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW((void)Kernel::linearGaussian(0.0), kfb::InvalidArgument);
  try {
    (void)kfb::kernelTypeFromString("rbf");
    FAIL();
  } catch (const kfb::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("linear, gauss or lingauss"), std::string::npos);
  }
  EXPECT_EQ(kfb::kernelTypeFromString(kfb::toString(kfb::KernelType::kLinearGaussian)),
            kfb::KernelType::kLinearGaussian);
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(3, 2), b = Eigen::MatrixXd::Random(3, 4);
  EXPECT_THROW((void)Kernel::linear().matrix(a, b), kfb::InvalidArgument);
  EXPECT_THROW((void)Kernel::linear()(Eigen::VectorXd::Ones(2), Eigen::VectorXd::Ones(3)),
               kfb::InvalidArgument);
}

}  // namespace
