// SPDX-License-Identifier: BSD-3-Clause
// Kernel expansions, the multi-stage surrogate and γ cross-validation.
#include <cmath>
#include <cstdlib>
#include <vector>

#include <gtest/gtest.h>

#include "kfb/errors.hpp"
#include "kfb/kernels/gamma-cross-validation.hpp"
#include "kfb/kernels/kernel-expansion.hpp"
#include "kfb/kernels/multi-stage-surrogate.hpp"
#include "kfb/kernels/vkoga.hpp"
#include "kfb_test/eigen-matchers.hpp"

namespace {

using kfb::Kernel;
using kfb::KernelExpansion;
using kfb::MultiStageSurrogate;

TEST(KernelExpansion, PointAndBatchEvaluationAgreeWithTheDefiningSum) {
  const Eigen::MatrixXd centers = Eigen::MatrixXd::Random(9, 3),
                        alpha = Eigen::MatrixXd::Random(9, 2);
  const Kernel kernel = Kernel::linearGaussian(0.7);
  const KernelExpansion s(kernel, centers, alpha);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(5, 3);
  const Eigen::MatrixXd batch = s.evaluateRows(x);
  for (int i = 0; i < 5; ++i) {
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(2);
    for (int j = 0; j < 9; ++j)
      sum += alpha.row(j).transpose() * kernel(x.row(i).transpose(), centers.row(j).transpose());
    EXPECT_EIGEN_NEAR(s.evaluate(x.row(i).transpose()), sum, 1e-14);
    EXPECT_EIGEN_NEAR(batch.row(i).transpose(), sum, 1e-14);
  }
  // Folding a constant map into the coefficients: (M s)(x).
  const Eigen::MatrixXd m = Eigen::MatrixXd::Random(4, 2);
  EXPECT_EIGEN_NEAR(s.transformed(m).evaluateRows(x), batch * m.transpose(), 1e-14);
  EXPECT_THROW(s.evaluate(Eigen::VectorXd::Ones(2)), kfb::InvalidArgument);
  EXPECT_THROW(KernelExpansion(kernel, centers, alpha.topRows(8)), kfb::InvalidArgument);
}

TEST(KernelExpansion, AnInputMapComparesZEqualsLxWithTheCentres) {
  // A non-square map R^4 -> R^3: the kernel sees only z = Lx.
  const Eigen::MatrixXd centers = Eigen::MatrixXd::Random(7, 3),
                        alpha = Eigen::MatrixXd::Random(7, 2), l = Eigen::MatrixXd::Random(3, 4);
  const Kernel kernel = Kernel::linearGaussian(0.4);
  const KernelExpansion s(kernel, centers, alpha, l);
  EXPECT_EQ(s.inputDim(), 4);
  EXPECT_EQ(s.centerDim(), 3);
  EXPECT_TRUE(s.hasInputMap());
  EXPECT_FALSE(s.hasDiagonalInputMap());
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(6, 4);
  const Eigen::MatrixXd batch = s.evaluateRows(x);
  for (int i = 0; i < 6; ++i) {
    const Eigen::VectorXd z = l * x.row(i).transpose();
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(2);
    for (int j = 0; j < 7; ++j)
      sum += alpha.row(j).transpose() * kernel(z, centers.row(j).transpose());
    EXPECT_EIGEN_NEAR(s.evaluate(x.row(i).transpose()), sum, 1e-14);
    EXPECT_EIGEN_NEAR(batch.row(i).transpose(), sum, 1e-14);
  }
  const Eigen::MatrixXd m = Eigen::MatrixXd::Random(5, 2);
  const KernelExpansion folded = s.transformed(m);
  EXPECT_TRUE(folded.inputMap() == l);
  EXPECT_EIGEN_NEAR(folded.evaluateRows(x), batch * m.transpose(), 1e-14);
  EXPECT_THROW(s.evaluate(Eigen::VectorXd::Ones(3)), kfb::InvalidArgument);
  EXPECT_THROW(KernelExpansion(kernel, centers, alpha, Eigen::MatrixXd::Ones(4, 4)),
               kfb::InvalidArgument);
  Eigen::MatrixXd bad = l;
  bad(1, 2) = std::nan("");
  EXPECT_THROW(KernelExpansion(kernel, centers, alpha, bad), kfb::InvalidArgument);
  // A diagonal map (per-coordinate scales, evaluated by products in evaluate()).
  const Eigen::Vector3d scales(1.0, 0.3, 2.0);
  const KernelExpansion scaled(kernel, centers, alpha, Eigen::MatrixXd(scales.asDiagonal()));
  EXPECT_TRUE(scaled.hasDiagonalInputMap());
  const Eigen::MatrixXd x3 = Eigen::MatrixXd::Random(6, 3);
  for (int i = 0; i < 6; ++i) {
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(2);
    for (int j = 0; j < 7; ++j)
      sum += alpha.row(j).transpose() *
             kernel(scales.cwiseProduct(x3.row(i).transpose()), centers.row(j).transpose());
    EXPECT_EIGEN_NEAR(scaled.evaluate(x3.row(i).transpose()), sum, 1e-14);
    EXPECT_EIGEN_NEAR(scaled.evaluateRows(x3).row(i).transpose(), sum, 1e-14);
  }
  // An empty map is none: the expansion of x itself.
  EXPECT_FALSE(KernelExpansion(kernel, centers, alpha, Eigen::MatrixXd()).hasInputMap());
}

TEST(MultiStageSurrogate, EachStageFitsTheResidualOfThePreviousOnes) {
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(600, 4);
  const Eigen::MatrixXd w = Eigen::MatrixXd::Random(3, 4);
  Eigen::MatrixXd y = x * w.transpose();
  y.col(0).array() += 0.3 * (2 * x.col(1).array()).sin();
  kfb::VkogaOptions options;
  options.max_centers = 4;
  MultiStageSurrogate surrogate(4, 3);
  const auto linear = kfb::Vkoga(options).fit(Kernel::linear(), x, y);
  surrogate.addStage(linear.expansion);
  const Eigen::MatrixXd r1 = surrogate.residual(x, y);
  EXPECT_EIGEN_NEAR(r1, y - linear.expansion.evaluateRows(x), 1e-13);
  options.max_centers = 50;
  const auto second = kfb::Vkoga(options).fit(Kernel::linearGaussian(0.5), x, r1);
  surrogate.addStage(second.expansion);
  ASSERT_EQ(surrogate.numStages(), 2);
  EXPECT_EQ(surrogate.numCenters(), linear.expansion.numCenters() + 50);
  // The sum interpolates Y at the second stage's centres, and its residual is the second fit's.
  const Eigen::MatrixXd r2 = surrogate.residual(x, y);
  for (Eigen::Index c : second.centers) EXPECT_LT(r2.row(c).norm(), 1e-9);
  EXPECT_NEAR(r2.rowwise().norm().maxCoeff(), second.max_residual, 1e-10);
  EXPECT_LT(second.max_residual, linear.max_residual);
  // Point evaluation is the sum of the stages.
  const Eigen::VectorXd x0 = x.row(17).transpose();
  EXPECT_EIGEN_NEAR(surrogate.evaluate(x0),
                    linear.expansion.evaluate(x0) + second.expansion.evaluate(x0), 1e-14);
  EXPECT_THROW(surrogate.addStage(KernelExpansion(Kernel::linear(), 4, 2)), kfb::InvalidArgument);
}

// A function that is itself a Gaussian expansion of width γ₀ = 1.5: on a grid spanning two
// decades either side, cross-validation must pick γ₀.
TEST(GammaCrossValidation, PicksTheWidthOfASyntheticGaussianExpansion) {
  const int n = 240;
  Eigen::MatrixXd x(n, 1);
  for (int i = 0; i < n; ++i) x(i, 0) = -4.0 + 8.0 * i / (n - 1);
  const double gamma0 = 1.5;
  Eigen::MatrixXd y(n, 1);
  for (int i = 0; i < n; ++i) {
    const double t = x(i, 0);
    y(i, 0) = std::exp(-gamma0 * (t + 2) * (t + 2)) -
              0.7 * std::exp(-gamma0 * (t - 0.5) * (t - 0.5)) +
              0.4 * std::exp(-gamma0 * (t - 2.5) * (t - 2.5));
  }
  kfb::VkogaOptions options;
  options.max_centers = 8;
  const kfb::GammaCrossValidation cv(options, 4);
  const std::vector<double> grid = {0.015, 0.15, 1.5, 15, 150};
  const auto result = cv.run(kfb::KernelType::kGaussian, grid, x, y);
  ASSERT_EQ(result.rms_error.size(), grid.size());
  EXPECT_EQ(result.bestGamma(), 1.5);
  for (std::size_t k = 0; k < grid.size(); ++k)
    if (k != 2) EXPECT_GT(result.rms_error[k], 10 * result.rms_error[2]) << "gamma " << grid[k];
}

// With per-point noise levels each fold's fit keeps its own points' levels: the curve against
// fits by hand on the fold splits, and a level mismatch in size is refused.
TEST(GammaCrossValidation, EachFoldFitKeepsItsPointsNoiseLevels) {
  std::srand(1);
  const Eigen::Index n = 90;
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(n, 2);
  const Eigen::MatrixXd y = (3 * x.col(0).array()).sin().matrix() + x.col(1);
  std::vector<long long> groups(n);
  Eigen::VectorXd levels(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    groups[std::size_t(i)] = i / 5;
    levels(i) = (i / 5) % 2 ? 0.1 : 1.0;
  }
  kfb::VkogaOptions options;
  options.max_centers = 12;
  options.regularization = 0.1;
  options.noise_levels = levels;
  const kfb::GammaCrossValidation cv(options, 3);
  const auto result = cv.run(kfb::KernelType::kGaussian, {2.0}, x, y, groups);
  const auto fold = cv.foldsOf(n, groups);
  double sum2 = 0;
  for (Eigen::Index k = 0; k < 3; ++k) {
    std::vector<Eigen::Index> train, test;
    for (Eigen::Index i = 0; i < n; ++i) (fold[std::size_t(i)] == k ? test : train).push_back(i);
    kfb::VkogaOptions own = options;
    own.noise_levels = levels(train);
    const auto fit =
        kfb::Vkoga(own).fit(kfb::Kernel::gaussian(2.0), x(train, Eigen::all), y(train, Eigen::all));
    sum2 += (y(test, Eigen::all) - fit.expansion.evaluateRows(x(test, Eigen::all))).squaredNorm();
  }
  EXPECT_NEAR(result.rms_error[0], std::sqrt(sum2 / double(n)), 1e-12);
  kfb::VkogaOptions alike = options;
  alike.noise_levels.resize(0);
  const auto plain =
      kfb::GammaCrossValidation(alike, 3).run(kfb::KernelType::kGaussian, {2.0}, x, y, groups);
  EXPECT_NE(plain.rms_error[0], result.rms_error[0]);
  options.noise_levels = levels.head(n - 1);
  EXPECT_THROW(
      kfb::GammaCrossValidation(options, 3).run(kfb::KernelType::kGaussian, {2.0}, x, y, groups),
      kfb::InvalidArgument);
}

TEST(GammaCrossValidation, FoldsFollowTheGroupsSoATrajectoryIsNeverSplit) {
  const kfb::GammaCrossValidation cv(kfb::VkogaOptions(), 3);
  const std::vector<long long> groups = {7, 7, 3, 3, 3, 9, 1, 1, 9};
  const auto fold = cv.foldsOf(9, groups);
  for (std::size_t i = 0; i < groups.size(); ++i)
    for (std::size_t j = 0; j < groups.size(); ++j)
      if (groups[i] == groups[j]) EXPECT_EQ(fold[i], fold[j]);
  // Sorted ids 1, 3, 7, 9 → folds 0, 1, 2, 0.
  EXPECT_EQ(fold[6], 0);
  EXPECT_EQ(fold[2], 1);
  EXPECT_EQ(fold[0], 2);
  EXPECT_EQ(fold[5], 0);
  EXPECT_THROW(cv.foldsOf(3, {1, 1, 2}), kfb::InvalidArgument);  // 2 groups for 3 folds
  EXPECT_THROW(kfb::GammaCrossValidation(kfb::VkogaOptions(), 1), kfb::InvalidArgument);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(10, 2), y = Eigen::MatrixXd::Random(10, 1);
  EXPECT_THROW(cv.run(kfb::KernelType::kLinear, {1.0}, x, y), kfb::InvalidArgument);
  EXPECT_THROW(cv.run(kfb::KernelType::kGaussian, {}, x, y), kfb::InvalidArgument);
  EXPECT_THROW(cv.run(kfb::KernelType::kGaussian, {1.0, -2.0}, x, y), kfb::InvalidArgument);
}

}  // namespace
