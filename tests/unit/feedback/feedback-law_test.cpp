// SPDX-License-Identifier: BSD-3-Clause
#include <memory>

#include <gtest/gtest.h>

#include "kfb/errors.hpp"
#include "kfb/feedback/box-limited-feedback-law.hpp"
#include "kfb/feedback/function-feedback-law.hpp"
#include "kfb/feedback/lqr-feedback-law.hpp"
#include "kfb/feedback/surrogate-feedback-law.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/kernels/vkoga.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/ocp/lqr.hpp"
#include "kfb_test/eigen-matchers.hpp"
#include "kfb_test/finite-difference.hpp"

namespace {

// The law is the minimiser of the Hamiltonian's u-part uᵀRu + uᵀ(Dᵀ E⁻ᵀ s): checked by
// perturbing u around it (the gradient 2Ru + B̃ᵀs vanishes there).
TEST(SurrogateFeedbackLaw, MinimisesTheHamiltonian) {
  const kfb::GstModel model;
  const int n = model.stateDim();
  kfb::MultiStageSurrogate s(n, n);
  s.addStage(kfb::KernelExpansion(kfb::Kernel::linearGaussian(0.03), Eigen::MatrixXd::Random(20, n),
                                  Eigen::MatrixXd::Random(20, n)));
  const kfb::SurrogateFeedbackLaw law(s, model);
  const Eigen::VectorXd x = model.startState(3, 1, 0.5, 0);
  const Eigen::VectorXd u = law.control(x);
  const Eigen::VectorXd sx = s.evaluate(x);
  // b = Dᵀ E⁻ᵀ s = (E⁻¹D)ᵀ s = B̃ᵀ s, with B̃ from the LQR's own factorisation.
  const kfb::Lqr lqr(model);
  const Eigen::VectorXd b = lqr.bTilde().transpose() * sx;
  const Eigen::MatrixXd r = kfb::makeGstOcp(model).R();
  auto hamiltonian = [&](const Eigen::VectorXd& v) { return v.dot(r * v) + v.dot(b); };
  EXPECT_EIGEN_NEAR(2 * r * u + b, Eigen::VectorXd::Zero(2), 1e-10 * b.norm());
  for (const Eigen::Vector2d& dv :
       {Eigen::Vector2d(1e-3, 0), Eigen::Vector2d(0, -1e-3), Eigen::Vector2d(-1e-3, 1e-3)})
    EXPECT_GT(hamiltonian(u + dv), hamiltonian(u));
  // Batch and folded evaluation agree: u = M s(x).
  EXPECT_EIGEN_NEAR(u, law.controlMap() * sx, 1e-12 * u.norm());
}

TEST(SurrogateFeedbackLaw, VkogaFitOfTheLqrGradientGivesTheLqrLaw) {
  const kfb::GstModel model;
  const kfb::Lqr lqr(model);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(500, model.stateDim());
  const Eigen::MatrixXd grad = x * (2 * lqr.p());
  kfb::VkogaOptions options;
  options.max_centers = 60;
  const auto fit = kfb::Vkoga(options).fit(kfb::Kernel::linear(), x, grad);
  kfb::MultiStageSurrogate s(model.stateDim(), model.stateDim());
  s.addStage(fit.expansion);
  const kfb::SurrogateFeedbackLaw law(s, model);
  const kfb::LqrFeedbackLaw exact(lqr);
  const Eigen::VectorXd x0 = model.startState(8, 4, 0, -10);
  EXPECT_EIGEN_NEAR(law.control(x0), exact.control(x0), 1e-8 * exact.control(x0).norm());
}

TEST(SurrogateFeedbackLaw, JacobianMatchesFiniteDifferences) {
  const kfb::GstModel model;
  const int n = model.stateDim();
  kfb::MultiStageSurrogate s(n, n);
  s.addStage(kfb::KernelExpansion(kfb::Kernel::linear(), Eigen::MatrixXd::Random(5, n),
                                  Eigen::MatrixXd::Random(5, n)));
  s.addStage(kfb::KernelExpansion(kfb::Kernel::linearGaussian(0.05),
                                  3 * Eigen::MatrixXd::Random(30, n),
                                  Eigen::MatrixXd::Random(30, n)));
  s.addStage(kfb::KernelExpansion(kfb::Kernel::gaussian(0.02), 3 * Eigen::MatrixXd::Random(10, n),
                                  Eigen::MatrixXd::Random(10, n)));
  // A stage with an input map onto R^8: the chain rule through z = Lx.
  s.addStage(kfb::KernelExpansion(kfb::Kernel::linearGaussian(0.1), Eigen::MatrixXd::Random(12, 8),
                                  Eigen::MatrixXd::Random(12, n), Eigen::MatrixXd::Random(8, n)));
  // And a diagonal one (per-coordinate scales, applied by products).
  const Eigen::VectorXd scales = Eigen::VectorXd::Random(n).cwiseAbs();
  s.addStage(kfb::KernelExpansion(kfb::Kernel::linearGaussian(0.05),
                                  3 * Eigen::MatrixXd::Random(9, n), Eigen::MatrixXd::Random(9, n),
                                  Eigen::MatrixXd(scales.asDiagonal())));
  const kfb::SurrogateFeedbackLaw law(s, model);
  const Eigen::VectorXd x = model.startState(2, 1, 0.5, -0.5) + 0.3 * Eigen::VectorXd::Random(n);
  // The allocation-free evaluation is the surrogate's own, folded by the control map.
  EXPECT_EIGEN_NEAR(law.control(x), law.controlMap() * s.evaluate(x), 1e-12);
  auto workspace = law.makeWorkspace();
  Eigen::MatrixXd j(2, n);
  ASSERT_TRUE(law.jacobian(x, j, workspace));
  const Eigen::MatrixXd fd = kfb_test::numericJacobian(
      [&](const Eigen::VectorXd& z) { return Eigen::VectorXd(law.control(z)); }, x);
  EXPECT_EIGEN_NEAR(j, fd, 1e-6 * (1 + fd.cwiseAbs().maxCoeff()));
  const kfb::Lqr lqr(model);
  ASSERT_TRUE(kfb::LqrFeedbackLaw(lqr).jacobian(x, j, workspace));
  EXPECT_EIGEN_NEAR(j, -lqr.gain(), 0.0);
}

TEST(SurrogateFeedbackLaw, RejectsMismatchedInput) {
  const kfb::GstModel model;
  kfb::MultiStageSurrogate wrong(5, 5);
  EXPECT_THROW(kfb::SurrogateFeedbackLaw(wrong, model), kfb::InvalidArgument);
  kfb::MultiStageSurrogate s(model.stateDim(), model.stateDim());
  const Eigen::MatrixXd not_spd = -Eigen::MatrixXd::Identity(2, 2);
  EXPECT_THROW(kfb::SurrogateFeedbackLaw(s, model.E(), model.D(), not_spd), kfb::InvalidArgument);
  const kfb::SurrogateFeedbackLaw law(s, model);
  EXPECT_THROW(law.control(Eigen::VectorXd::Ones(3)), kfb::InvalidArgument);
  EXPECT_EIGEN_NEAR(law.control(Eigen::VectorXd::Ones(model.stateDim())), Eigen::VectorXd::Zero(2),
                    0.0);  // no stages: s ≡ 0
}

// For diagonal R, clipping −½R⁻¹b to the box is the exact minimiser of uᵀRu + bᵀu over the box:
// checked against a brute-force grid search.
TEST(BoxLimitedFeedbackLaw, ClippingIsTheExactBoxMinimiserForDiagonalR) {
  const Eigen::Matrix2d r = Eigen::Vector2d(0.1, 0.3).asDiagonal();
  const Eigen::Vector2d b(0.5, -0.2);  // unconstrained minimiser (−2.5, 1/3)
  const Eigen::MatrixXd gain = Eigen::MatrixXd::Zero(2, 1);
  auto inner = std::make_shared<kfb::FunctionFeedbackLaw>(
      1, 2, [&](const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd> u) {
        u = -0.5 * r.inverse() * b;
      });
  const Eigen::Vector2d lower(-1, -1), upper(1, 0.2);
  const kfb::BoxLimitedFeedbackLaw law(inner, lower, upper);
  const Eigen::VectorXd u = law.control(Eigen::VectorXd::Zero(1));
  EXPECT_EIGEN_NEAR(u, Eigen::Vector2d(-1, 0.2), 0.0);
  auto h = [&](const Eigen::Vector2d& v) { return v.dot(r * v) + b.dot(v); };
  double best = 1e300;
  for (int i = 0; i <= 200; ++i)
    for (int j = 0; j <= 120; ++j)
      best = std::min(best, h(Eigen::Vector2d(-1 + 0.01 * i, -1 + 0.01 * j)));
  EXPECT_LE(h(u), best + 1e-12);
  EXPECT_TRUE(kfb::BoxLimitedFeedbackLaw::isExactFor(r));
  EXPECT_FALSE(kfb::BoxLimitedFeedbackLaw::isExactFor(Eigen::Matrix2d::Ones() +
                                                      Eigen::Matrix2d::Identity()));
  EXPECT_THROW(kfb::BoxLimitedFeedbackLaw(inner, upper, lower), kfb::InvalidArgument);
  EXPECT_THROW(
      kfb::BoxLimitedFeedbackLaw(inner, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3)),
      kfb::InvalidArgument);
}

}  // namespace
