// SPDX-License-Identifier: BSD-3-Clause
// The bad-input matrix (docs/reliability.md): for every kind of bad input a user can hand the
// library, the exception type and the words its message must contain (what was wrong, and where).
// File formats and the CLI have their own, finer tests (surrogate-file, sample-set, kfb-cli).
#include <cmath>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "kfb/data/sample-set-file.hpp"
#include "kfb/feedback/closed-loop.hpp"
#include "kfb/kernels/surrogate-file.hpp"
#include "kfb/kfb.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb_test/expect-error.hpp"

namespace {

using kfb::InvalidArgument;
using kfb_test::throwsWith;
using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

class BadInput : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = new kfb::GstModel(); }
  static void TearDownTestSuite() { delete model_; }
  static const kfb::GstModel& model() { return *model_; }
  static kfb::GstModel* model_;
};
kfb::GstModel* BadInput::model_ = nullptr;

TEST_F(BadInput, DimensionMismatches) {
  const kfb::Lqr lqr(model());
  const kfb::OpenLoopSolver solver(model(), kfb::OpenLoopOptions());
  EXPECT_TRUE(throwsWith<InvalidArgument>([&] { solver.solve(Eigen::VectorXd::Zero(5)); },
                                          {"x0", "length 5", "expected 36"}));
  EXPECT_TRUE(throwsWith<InvalidArgument>([&] { lqr.value(Eigen::VectorXd::Zero(35)); },
                                          {"state x", "35", "36"}));
  const kfb::LqrFeedbackLaw law(lqr);
  const kfb::ClosedLoopSimulator simulator(model());
  EXPECT_TRUE(throwsWith<InvalidArgument>(
      [&] { simulator.simulate(law, Eigen::VectorXd::Ones(4)); }, {"x0", "length 4", "36"}));
  const kfb::Kernel kernel = kfb::Kernel::gaussian(1.0);
  EXPECT_TRUE(throwsWith<InvalidArgument>(
      [&] { kfb::Vkoga().fit(kernel, Eigen::MatrixXd::Ones(10, 3), Eigen::MatrixXd::Ones(9, 2)); },
      {"10 points", "9"}));
  const kfb::KernelExpansion expansion(kernel, Eigen::MatrixXd::Ones(2, 3),
                                       Eigen::MatrixXd::Ones(2, 4));
  EXPECT_TRUE(throwsWith<InvalidArgument>([&] { expansion.evaluate(Eigen::VectorXd::Ones(2)); },
                                          {"2", "3"}));
  kfb::MultiStageSurrogate small(4, 4);
  EXPECT_TRUE(throwsWith<InvalidArgument>([&] { kfb::SurrogateFeedbackLaw(small, model()); },
                                          {"surrogate maps R^4", "36"}));
}

TEST_F(BadInput, NonFiniteValues) {
  const kfb::OpenLoopSolver solver(model(), kfb::OpenLoopOptions());
  Eigen::VectorXd x0 = model().startState(9, 0, 0, 0);
  x0(7) = kNaN;
  EXPECT_TRUE(throwsWith<InvalidArgument>([&] { solver.solve(x0); }, {"x0", "NaN or Inf"}));
  EXPECT_TRUE(throwsWith<InvalidArgument>([&] { model().startState(9, kInf, 0, 0); },
                                          {"start state dy", "inf", "finite"}));
  Eigen::MatrixXd x = Eigen::MatrixXd::Ones(10, 3);
  x(4, 1) = kNaN;
  EXPECT_TRUE(throwsWith<InvalidArgument>(
      [&] { kfb::Vkoga().fit(kfb::Kernel::linear(), x, Eigen::MatrixXd::Ones(10, 2)); }, {"NaN"}));
  kfb::GstParameters p;
  p.material.young = kNaN;
  EXPECT_TRUE(throwsWith<InvalidArgument>([&] { kfb::GstModel{p}; },
                                          {"material.young", "nan", "out of range"}));
  p = kfb::GstParameters();
  p.obstacle.center.x() = kInf;
  EXPECT_TRUE(throwsWith<InvalidArgument>([&] { kfb::GstModel{p}; }, {"obstacle.center"}));
}

TEST_F(BadInput, WeightsThatAreNotPositiveDefinite) {
  // Through the model parameters (R = r_u·I₂, Q from q_pos, q_vel) ...
  kfb::GstParameters p;
  p.cost.r_u = 0;
  EXPECT_TRUE(throwsWith<InvalidArgument>([&] { kfb::GstModel{p}; }, {"cost.r_u = 0", "> 0"}));
  p = kfb::GstParameters();
  p.cost.q_vel = -1;
  EXPECT_TRUE(throwsWith<InvalidArgument>([&] { kfb::GstModel{p}; }, {"cost.q_vel = -1"}));
  // ... and as matrices handed to the LQR and the feedback law.
  const Sparse e = model().E(), a = model().A(), d = model().D(), q = kfb::makeGstOcp(model()).Q();
  const Eigen::MatrixXd indefinite_r = Eigen::Vector2d(1, -1).asDiagonal();
  EXPECT_TRUE(throwsWith<InvalidArgument>([&] { kfb::Lqr(e, a, d, q, indefinite_r); },
                                          {"R", "positive definite"}));
  EXPECT_TRUE(throwsWith<InvalidArgument>(
      [&] { kfb::Lqr(e, a, d, Sparse(-q), kfb::makeGstOcp(model()).R()); }, {"Q", "semidefinite"}));
  kfb::MultiStageSurrogate s(36, 36);
  EXPECT_TRUE(throwsWith<InvalidArgument>([&] { kfb::SurrogateFeedbackLaw(s, e, d, indefinite_r); },
                                          {"R", "positive definite"}));
}

TEST_F(BadInput, SingularMassMatrix) {
  Sparse e = model().E();
  e.prune([](Eigen::Index row, Eigen::Index col, double) { return row != 3 && col != 3; });
  EXPECT_TRUE(throwsWith<InvalidArgument>(
      [&] {
        kfb::Lqr(e, model().A(), model().D(), kfb::makeGstOcp(model()).Q(),
                 kfb::makeGstOcp(model()).R());
      },
      {"E is", "singular", "invertible"}));
  kfb::MultiStageSurrogate s(36, 36);
  EXPECT_TRUE(throwsWith<InvalidArgument>(
      [&] { kfb::SurrogateFeedbackLaw(s, e, model().D(), kfb::makeGstOcp(model()).R()); },
      {"E is singular"}));
}

TEST_F(BadInput, KernelWidthGammaNotPositive) {
  for (double gamma : {0.0, -0.5, kNaN, kInf}) {
    EXPECT_TRUE(
        throwsWith<InvalidArgument>([&] { (void)kfb::Kernel::gaussian(gamma); }, {"gamma", "> 0"}))
        << gamma;
    EXPECT_TRUE(throwsWith<InvalidArgument>([&] { (void)kfb::Kernel::linearGaussian(gamma); },
                                            {"gamma", "> 0"}))
        << gamma;
  }
  const kfb::GammaCrossValidation cv(kfb::VkogaOptions(), 2);
  EXPECT_TRUE(throwsWith<InvalidArgument>(
      [&] {
        cv.run(kfb::KernelType::kGaussian, {0.1, -2.0}, Eigen::MatrixXd::Ones(4, 2),
               Eigen::MatrixXd::Ones(4, 2));
      },
      {"gamma = -2"}));
}

TEST_F(BadInput, EmptyData) {
  EXPECT_TRUE(throwsWith<InvalidArgument>(
      [&] {
        kfb::Vkoga().fit(kfb::Kernel::linear(), Eigen::MatrixXd(0, 3), Eigen::MatrixXd(0, 2));
      },
      {"empty"}));
  const kfb::GammaCrossValidation cv(kfb::VkogaOptions(), 2);
  EXPECT_TRUE(throwsWith<InvalidArgument>(
      [&] {
        cv.run(kfb::KernelType::kGaussian, {0.1}, Eigen::MatrixXd(0, 2), Eigen::MatrixXd(0, 2));
      },
      {"0"}));
  // An empty data-set file is a file error that names the file.
  std::istringstream nothing("");
  EXPECT_TRUE(throwsWith<kfb::FileError>([&] { kfb::readSampleSet(nothing, "empty.kfbd"); },
                                         {"empty.kfbd"}));
  std::istringstream no_surrogate("");
  EXPECT_TRUE(throwsWith<kfb::FileError>([&] { kfb::readSurrogate(no_surrogate, "empty.kfbs"); },
                                         {"empty.kfbs"}));
}

TEST_F(BadInput, StartStateInsideTheObstacle) {
  // Shifted by (4, −2), the body's corner node (0, 0) sits at (4, −2): 1.12 from the centre
  // (5, −1.5) of the ball of radius 2.
  const Eigen::VectorXd inside = model().startState(4, -2, 0, 0);
  ASSERT_GT(kfb::makeGstObstacle(model()).maxConstraint(inside), 0);
  const kfb::OpenLoopSolver solver(model(), kfb::OpenLoopOptions());
  EXPECT_TRUE(throwsWith<InvalidArgument>([&] { solver.solve(inside); },
                                          {"x0 starts inside the obstacle", "C = ", "> 0"}));
  const kfb::LqrFeedbackLaw law{kfb::Lqr(model())};
  EXPECT_TRUE(
      throwsWith<InvalidArgument>([&] { kfb::ClosedLoopSimulator(model()).simulate(law, inside); },
                                  {"x0 starts inside the obstacle"}));
  // Without the obstacle the same start is fine, and so is a start that only touches the ball.
  kfb::OpenLoopOptions free;
  free.with_obstacle = false;
  EXPECT_TRUE(kfb::OpenLoopSolver(model(), free).solve(inside).converged());
  EXPECT_NO_THROW(
      kfb::makeGstObstacle(model()).requireFeasible("x0", model().startState(9, 0, 0, 0)));
}

}  // namespace
