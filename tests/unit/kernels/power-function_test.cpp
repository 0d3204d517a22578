// SPDX-License-Identifier: BSD-3-Clause
// The power function against VKOGA's own (Newton-basis) power, a dense solve, and its limits.
#include "kfb/kernels/power-function.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/LU>

#include "kfb/errors.hpp"
#include "kfb/kernels/kernel-expansion.hpp"
#include "kfb/kernels/vkoga.hpp"

namespace {

using kfb::Kernel;
using kfb::PowerFunction;

TEST(PowerFunction, EqualsTheMaximumVkogaReportsOverItsNonCentres) {
  // P-greedy: VKOGA updates P² along its Newton basis; here P² comes from a Cholesky factor of K.
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(400, 4);
  const Eigen::MatrixXd y = x.col(0).array().sin().matrix();
  kfb::VkogaOptions options;
  options.rule = kfb::SelectionRule::kP;
  options.max_centers = 60;
  const Kernel kernel = Kernel::linearGaussian(0.7);
  const auto fit = kfb::Vkoga(options).fit(kernel, x, y);
  const PowerFunction power(fit.expansion);
  EXPECT_EQ(power.numCenters(), 60);
  double max_power = 0;
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    max_power = std::max(max_power, std::sqrt(power.squared(x.row(i).transpose())));
  EXPECT_NEAR(max_power, fit.max_power, 1e-6 * fit.max_power);
  for (const Eigen::Index c : fit.centers)
    EXPECT_LT(power.relative(x.row(c).transpose()), 1e-5) << "a centre";
}

TEST(PowerFunction, MatchesADenseSolveAndTendsToOneFarFromTheData) {
  const Eigen::MatrixXd centers = Eigen::MatrixXd::Random(12, 3);
  const Kernel kernel = Kernel::gaussian(2.0);
  const PowerFunction power(kernel, centers);
  const Eigen::Vector3d x(0.3, -0.2, 0.5);
  const Eigen::MatrixXd k = kernel.matrix(centers, centers);
  const Eigen::VectorXd kx = kernel.matrix(centers, x.transpose());
  const double direct = kernel(x, x) - kx.dot(k.fullPivLu().solve(kx));
  EXPECT_NEAR(power.squared(x), direct, 1e-10);
  EXPECT_EQ(power.shift(), 0.0);
  EXPECT_NEAR(power.relative(Eigen::Vector3d(30, 0, 0)), 1.0, 1e-12);
  EXPECT_EQ(PowerFunction(Kernel::linearGaussian(1.0), centers).relative(Eigen::Vector3d::Zero()),
            0.0);  // k(0, 0) = 0: nothing unknown there
}

TEST(PowerFunction, OfAnExpansionWithAnInputMapIsThePowerAtLx) {
  const Eigen::MatrixXd centers = Eigen::MatrixXd::Random(10, 2), l = Eigen::MatrixXd::Random(2, 5);
  const Kernel kernel = Kernel::linearGaussian(1.5);
  const PowerFunction mapped(
      kfb::KernelExpansion(kernel, centers, Eigen::MatrixXd::Ones(10, 1), l));
  const PowerFunction plain(kernel, centers);
  EXPECT_EQ(mapped.inputDim(), 5);
  const Eigen::VectorXd x = Eigen::VectorXd::Random(5);
  EXPECT_EQ(mapped.squared(x), plain.squared(l * x));
  EXPECT_EQ(mapped.relative(x), plain.relative(l * x));
  EXPECT_THROW(mapped.squared(Eigen::Vector2d(0, 0)), kfb::InvalidArgument);
}

TEST(PowerFunction, RejectsNoCentresAndWrongSizes) {
  EXPECT_THROW(PowerFunction(Kernel::gaussian(1.0), Eigen::MatrixXd(0, 3)), kfb::InvalidArgument);
  const PowerFunction power(Kernel::gaussian(1.0), Eigen::MatrixXd::Random(4, 3));
  EXPECT_THROW(power.squared(Eigen::Vector2d(0, 0)), kfb::InvalidArgument);
  Eigen::MatrixXd bad = Eigen::MatrixXd::Random(4, 3);
  bad(1, 2) = std::nan("");
  EXPECT_THROW(PowerFunction(Kernel::gaussian(1.0), bad), kfb::InvalidArgument);
}

}  // namespace
