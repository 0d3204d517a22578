// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/bvp/bvp-solution.hpp"

#include <random>

#include <gtest/gtest.h>

#include "kfb/errors.hpp"
#include "kfb_test/expect-error.hpp"

namespace {

using Solution = kfb::BvpSolutionTpl<double>;

// A random piecewise cubic (or quartic, with midpoints) on an uneven mesh of [0, 2]: any values
// define an interpolant, and tailFrom must reproduce it wherever it is cut.
Solution randomSolution(bool with_midpoints, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> step(0.05, 0.4), value(-1, 1);
  std::vector<double> nodes = {0};
  while (nodes.back() < 1.55) nodes.push_back(nodes.back() + step(rng));  // ends below 1.95
  nodes.push_back(2);
  Solution s;
  s.status = kfb::BvpStatus::kConverged;
  s.t = Eigen::Map<const Eigen::VectorXd>(nodes.data(), Eigen::Index(nodes.size()));
  const Eigen::Index m = s.t.size();
  s.y = Eigen::MatrixXd::NullaryExpr(3, m, [&] { return value(rng); });
  s.dy = Eigen::MatrixXd::NullaryExpr(3, m, [&] { return value(rng); });
  if (with_midpoints) s.y_mid = Eigen::MatrixXd::NullaryExpr(3, m - 1, [&] { return value(rng); });
  s.error_estimate = Eigen::VectorXd::LinSpaced(m - 1, 1, double(m - 1));
  s.max_error_estimate = s.error_estimate.maxCoeff();
  return s;
}

void expectSameInterpolant(const Solution& whole, const Solution& tail, double t0) {
  const double length = whole.t(whole.t.size() - 1) - t0;
  ASSERT_NEAR(tail.t(tail.t.size() - 1), length, 1e-14);
  EXPECT_EQ(tail.t(0), 0.0);
  for (int k = 0; k <= 400; ++k) {
    const double tau = length * k / 400.0;
    EXPECT_LT((tail.evaluate(tau) - whole.evaluate(t0 + tau)).norm(), 1e-12) << "at " << tau;
    EXPECT_LT((tail.evaluateDerivative(tau) - whole.evaluateDerivative(t0 + tau)).norm(), 1e-11)
        << "at " << tau;
  }
}

class TailFrom : public ::testing::TestWithParam<bool> {};

TEST_P(TailFrom, ReproducesTheInterpolantInsideAnInterval) {
  const Solution whole = randomSolution(GetParam(), 3);
  for (double t0 : {0.0, 0.013, 0.77, 1.999}) {
    const Solution tail = whole.tailFrom(t0);
    expectSameInterpolant(whole, tail, t0);
    EXPECT_EQ(tail.y_mid.cols(), GetParam() ? tail.t.size() - 1 : 0);
    // The cut interval keeps its estimate; the others keep theirs.
    ASSERT_EQ(tail.error_estimate.size(), tail.t.size() - 1);
    EXPECT_EQ(tail.error_estimate(tail.error_estimate.size() - 1),
              whole.error_estimate(whole.error_estimate.size() - 1));
    EXPECT_EQ(tail.max_error_estimate, tail.error_estimate.maxCoeff());
  }
}

TEST_P(TailFrom, OnANodeCutsNoInterval) {
  const Solution whole = randomSolution(GetParam(), 5);
  const Eigen::Index node = 3;
  for (double t0 : {whole.t(node), whole.t(node) - 1e-15, whole.t(node) + 1e-15}) {
    const Solution tail = whole.tailFrom(t0);
    EXPECT_EQ(tail.t.size(), whole.t.size() - node) << "t0 = " << t0;
    EXPECT_LT((tail.y.col(0) - whole.y.col(node)).norm(), 1e-13);
    expectSameInterpolant(whole, tail, t0);
  }
}

INSTANTIATE_TEST_SUITE_P(Interpolants, TailFrom, ::testing::Bool(), [](const auto& info) {
  return info.param ? std::string("Quartic") : std::string("Cubic");
});

TEST(TailFromBadInput, OutsideTheMeshIsRefused) {
  const Solution whole = randomSolution(false, 7);
  for (double t0 : {-0.1, 2.0, 3.0, std::nan("")})
    EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>([&] { (void)whole.tailFrom(t0); },
                                                           {"tailFrom t0", "in [0, 2)"}));
}

}  // namespace
