// SPDX-License-Identifier: BSD-3-Clause
// Feedback evaluation must not touch the heap (a real-time control loop cannot): Eigen's runtime
// malloc check (EIGEN_RUNTIME_NO_MALLOC, defined for this test only) aborts on any allocation
// while it is switched off. This test compiles the templates itself (header-only), so the check
// covers all the code on the path.
#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "this test must be compiled with EIGEN_RUNTIME_NO_MALLOC"
#endif

// Eigen checks malloc through eigen_assert, which NDEBUG (Release) switches off: keep it on here.
#include <cstdio>
#include <cstdlib>
#define eigen_assert(x)                                         \
  do {                                                          \
    if (!(x)) {                                                 \
      std::fprintf(stderr, "Eigen assertion failed: %s\n", #x); \
      std::abort();                                             \
    }                                                           \
  } while (false)

#include <gtest/gtest.h>

#include "kfb/feedback/box-limited-feedback-law.hpp"
#include "kfb/feedback/lqr-feedback-law.hpp"
#include "kfb/feedback/projected-feedback-law.hpp"
#include "kfb/feedback/surrogate-feedback-law.hpp"
#include "kfb/fem/gst-model.hpp"

namespace {

template <typename Law>
void expectAllocationFree(const Law& law, const Eigen::VectorXd& x) {
  auto workspace = law.makeWorkspace();
  Eigen::VectorXd u(law.controlDim());
  law.evaluate(x, u, workspace);  // warm-up outside the check
  const Eigen::VectorXd expected = u;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int i = 0; i < 10; ++i) law.evaluate(x, u, workspace);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_TRUE(u == expected);
}

TEST(FeedbackEvaluation, IsAllocationFree) {
  const kfb::GstModelTpl<double> model;
  const int n = model.stateDim();
  const Eigen::VectorXd x = model.startState(8, 4, 0, -10);
  // Any 2 × N gain: evaluation does not depend on where it came from, and solving the Riccati
  // equation here (header-only) would double this file's compile time.
  expectAllocationFree(kfb::LqrFeedbackLawTpl<double>(Eigen::MatrixXd::Random(2, n)), x);

  // The benchmark's shape: 28 linear + 566 linear×Gaussian centres.
  kfb::MultiStageSurrogateTpl<double> s(n, n);
  s.addStage(kfb::KernelExpansionTpl<double>(kfb::KernelTpl<double>::linear(),
                                             Eigen::MatrixXd::Random(28, n),
                                             Eigen::MatrixXd::Random(28, n)));
  s.addStage(kfb::KernelExpansionTpl<double>(kfb::KernelTpl<double>::linearGaussian(0.03),
                                             Eigen::MatrixXd::Random(566, n),
                                             Eigen::MatrixXd::Random(566, n)));
  auto law = std::make_shared<kfb::SurrogateFeedbackLawTpl<double>>(s, model);
  expectAllocationFree(*law, x);
  expectAllocationFree(kfb::BoxLimitedFeedbackLawTpl<double>(law, Eigen::Vector2d(-50, -50),
                                                             Eigen::Vector2d(50, 50)),
                       x);
  // A stage with an input map (the pipeline's velocity_scale): z = Lx goes to the workspace.
  kfb::MultiStageSurrogateTpl<double> mapped(n, n);
  mapped.addStage(kfb::KernelExpansionTpl<double>(
      kfb::KernelTpl<double>::linearGaussian(0.03), Eigen::MatrixXd::Random(100, n),
      Eigen::MatrixXd::Random(100, n), Eigen::MatrixXd::Random(n, n)));
  expectAllocationFree(kfb::SurrogateFeedbackLawTpl<double>(mapped, model), x);
  // A reduced law on the full plant: a law of a 24-dimensional reduced state, projected.
  const int r = 24;
  const kfb::LqrFeedbackLawTpl<double> reduced_lqr(Eigen::MatrixXd::Random(2, r));
  expectAllocationFree(
      kfb::ProjectedFeedbackLawTpl<double>(reduced_lqr, Eigen::MatrixXd::Random(r / 2, n / 2), 2),
      x);
}

// The check itself works: an allocating expression under it aborts.
TEST(FeedbackEvaluationDeathTest, TheMallocCheckCatchesAllocations) {
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Eigen::VectorXd v(1000);
        v.setZero();
      },
      "Eigen assertion failed");
}

}  // namespace
