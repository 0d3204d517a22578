// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/feedback/closed-loop.hpp"
#include "kfb/ocp/gst-ocp.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "kfb/errors.hpp"
#include "kfb/feedback/function-feedback-law.hpp"
#include "kfb/feedback/lqr-feedback-law.hpp"
#include "kfb/feedback/surrogate-feedback-law.hpp"
#include "kfb/feedback/trajectory-error.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/kernels/multi-stage-surrogate.hpp"
#include "kfb/ocp/lqr.hpp"
#include "kfb_test/eigen-matchers.hpp"
#include "kfb_test/finite-difference.hpp"
#include "lqr-loop-fixture.hpp"

namespace {

using kfb::ClosedLoopOptions;
using kfb::ClosedLoopSimulator;

class ClosedLoop : public LqrLoopFixture {
 protected:
  // Tight tolerances: these tests compare against closed forms to 1e-6 and better.
  static ClosedLoopOptions lqOptions() {
    ClosedLoopOptions o;
    o.with_obstacle = false;
    o.rel_tol = 1e-9;
    o.abs_tol = 1e-11;
    return o;
  }
};

TEST_F(ClosedLoop, LqrLawMatchesTheMatrixExponential) {
  const ClosedLoopSimulator sim(*model_, lqOptions());
  const kfb::LqrFeedbackLaw law(*lqr_);
  const Eigen::VectorXd x0 = model_->startState(8, 4, 0, -10);
  const auto r = sim.simulate(law, x0);
  ASSERT_EQ(r.t.size(), 2201);
  EXPECT_DOUBLE_EQ(r.t(2200), 22.0);
  const Eigen::MatrixXd acl = closedLoopMatrix();
  double worst = 0;
  for (Eigen::Index k = 0; k < r.t.size(); k += 50) {
    const Eigen::VectorXd exact = (acl * r.t(k)).exp() * x0;
    worst = std::max(worst, (r.x.col(k) - exact).norm() / x0.norm());
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(r.rhs_evaluations, r.steps);
}

// Along the optimal closed loop d/dt(xᵀPx) = −(xᵀQx + uᵀRu), so the cost over [0, T] is exactly
// x0ᵀPx0 − x(T)ᵀPx(T); the tail x(T)ᵀPx(T) is the horizon-truncation error.
TEST_F(ClosedLoop, LqrCostIsTheValueFunctionUpToTheTruncationError) {
  const ClosedLoopSimulator sim(*model_, lqOptions());
  const kfb::LqrFeedbackLaw law(*lqr_);
  for (const auto& s : {std::array<double, 4>{8, 4, 0, 0}, std::array<double, 4>{9, 0, 0, 0}}) {
    const Eigen::VectorXd x0 = model_->startState(s[0], s[1], s[2], s[3]);
    const auto r = sim.simulate(law, x0);
    const Eigen::VectorXd xt = r.x.col(r.x.cols() - 1);
    const double tail = lqr_->value(xt);
    EXPECT_LT(tail, 1e-12 * lqr_->value(x0));  // e^{−2·1.05·22}: negligible
    EXPECT_NEAR(r.cost, lqr_->value(x0) - tail, 1e-6 * lqr_->value(x0));
  }
}

TEST_F(ClosedLoop, SurrogateReproducingTwoPxGivesTheLqrTrajectory) {
  const int n = model_->stateDim();
  // s(x) = Σⱼ αⱼ⟨x, eⱼ⟩ = αᵀx with α = 2P: the exact ∇v as a linear-kernel expansion.
  kfb::MultiStageSurrogate s(n, n);
  s.addStage(
      kfb::KernelExpansion(kfb::Kernel::linear(), Eigen::MatrixXd::Identity(n, n), 2 * lqr_->p()));
  const kfb::SurrogateFeedbackLaw law(s, *model_);
  // The folded map M = −½R⁻¹Dᵀ E⁻ᵀ gives M·2P = −G, the LQR gain computed independently.
  EXPECT_EIGEN_NEAR(law.controlMap() * 2 * lqr_->p(), -lqr_->gain(),
                    1e-10 * lqr_->gain().cwiseAbs().maxCoeff());
  const Eigen::VectorXd x0 = model_->startState(9, 0, 0, 0);
  const ClosedLoopSimulator sim(*model_, lqOptions());
  const auto with_surrogate = sim.simulate(law, x0);
  const auto with_lqr = sim.simulate(kfb::LqrFeedbackLaw(*lqr_), x0);
  EXPECT_LT(kfb::l2Error(with_lqr.x, with_surrogate.x), 1e-8);
  EXPECT_NEAR(with_surrogate.cost, with_lqr.cost, 1e-8 * with_lqr.cost);
}

TEST_F(ClosedLoop, UserLambdaLawAndAdamsAgreeWithTheBuiltInLaw) {
  const Eigen::MatrixXd g = lqr_->gain();
  const kfb::FunctionFeedbackLaw lambda(model_->stateDim(), 2,
                                        [&g](const Eigen::Ref<const Eigen::VectorXd>& x,
                                             Eigen::Ref<Eigen::VectorXd> u) { u = -g * x; });
  const Eigen::VectorXd x0 = model_->startState(8, 4, 0, 0);
  const auto reference =
      ClosedLoopSimulator(*model_, lqOptions()).simulate(kfb::LqrFeedbackLaw(*lqr_), x0);
  // Same law; the lambda has no analytic Jacobian, so Newton differs: agreement to the tolerance.
  EXPECT_LT(
      kfb::l2Error(reference.x, ClosedLoopSimulator(*model_, lqOptions()).simulate(lambda, x0).x),
      1e-7);
  ClosedLoopOptions adams = lqOptions();
  adams.method = ClosedLoopOptions::Method::kAdams;
  const auto r = ClosedLoopSimulator(*model_, adams).simulate(lambda, x0);
  EXPECT_LT(kfb::l2Error(reference.x, r.x), 1e-6);
  EXPECT_EQ(r.jacobian_evaluations, 0);
}

// A constant force w on the gripper: E ẋ = A x + D(−G x + w) settles at x* = −(A − DG)⁻¹ D w.
TEST_F(ClosedLoop, ConstantDisturbanceForceMovesTheEquilibriumAsPredicted) {
  const Eigen::Vector2d w(3.0, -1.5);
  const Eigen::MatrixXd a = Eigen::MatrixXd(model_->A()), d = Eigen::MatrixXd(model_->D());
  const Eigen::VectorXd expected = -(a - d * lqr_->gain()).partialPivLu().solve(d * w);
  ASSERT_GT(expected.norm(), 0.1);
  const kfb::Disturbance force = [&](double, Eigen::Ref<Eigen::VectorXd> out) { out = d * w; };
  const auto r = ClosedLoopSimulator(*model_, lqOptions())
                     .simulate(kfb::LqrFeedbackLaw(*lqr_), model_->startState(2, 1, 0, 0), force);
  EXPECT_LT((r.x.col(r.x.cols() - 1) - expected).norm(), 1e-6 * expected.norm());
}

// A constant measurement bias b: u = −G(x + b) settles at x* = (A − DG)⁻¹ D G b.
TEST_F(ClosedLoop, MeasurementHookFeedsTheControllerWhatItMeasures) {
  const Eigen::VectorXd b = model_->startState(0.5, 0.2, 0, 0);
  const Eigen::MatrixXd a = Eigen::MatrixXd(model_->A()), d = Eigen::MatrixXd(model_->D());
  const Eigen::VectorXd expected =
      (a - d * lqr_->gain()).partialPivLu().solve(d * lqr_->gain() * b);
  const kfb::Measurement biased = [&](double, const Eigen::Ref<const Eigen::VectorXd>& x,
                                      Eigen::Ref<Eigen::VectorXd> measured) { measured = x + b; };
  const auto r =
      ClosedLoopSimulator(*model_, lqOptions())
          .simulate(kfb::LqrFeedbackLaw(*lqr_), model_->startState(2, 1, 0, 0), {}, biased);
  EXPECT_LT((r.x.col(r.x.cols() - 1) - expected).norm(), 1e-6 * expected.norm());
  // The recorded control is the one applied, from the biased measurement.
  EXPECT_EIGEN_NEAR(r.u.col(0), -lqr_->gain() * (r.x.col(0) + b), 1e-12);
}

TEST_F(ClosedLoop, ObstacleMetricsArePenetrationAndPenalisedCost) {
  ClosedLoopOptions o = lqOptions();
  o.with_obstacle = true;
  const Eigen::VectorXd x0 = model_->startState(9, 0, 0, 0);
  const auto with = ClosedLoopSimulator(*model_, o).simulate(kfb::LqrFeedbackLaw(*lqr_), x0);
  const auto without =
      ClosedLoopSimulator(*model_, lqOptions()).simulate(kfb::LqrFeedbackLaw(*lqr_), x0);
  // The law ignores the obstacle; the trajectories differ only by the integrator's error control
  // (the cost, an extra state, differs).
  EXPECT_LT(kfb::l2Error(with.x, without.x), 1e-6);
  // The LQR path from x0,2 cuts through the ball: positive penetration, and the penalty adds cost.
  // Penetration from the spec's geometry (docs/benchmark.md §1–4, written out here): the free nodes
  // (i, j), j < ny, of the 3 × 2 mesh of unit squares in id order, displaced by their q entries,
  // against the ball at (5, −1.5) with r = 2 — the maximum over the output grid.
  double penetration = -1e300;
  for (Eigen::Index k = 0; k < with.x.cols(); ++k)
    for (int node = 0; node < 8; ++node) {
      const Eigen::Vector2d position(node % 4 + with.x(2 * node, k),
                                     node / 4 + with.x(2 * node + 1, k));
      penetration =
          std::max(penetration, 4.0 - (Eigen::Vector2d(5, -1.5) - position).squaredNorm());
    }
  EXPECT_NEAR(with.max_penetration, penetration, 1e-12);
  EXPECT_GT(with.max_penetration, 0);
  EXPECT_GT(with.cost, without.cost);
}

// The Jacobian handed to CVODE's Newton iteration against central differences of the right-hand
// side it integrates, at a moving state beside the ball (penalty active), for the LQR law and
// for a surrogate law with a nonlinear (linear×Gaussian) stage.
TEST_F(ClosedLoop, NewtonJacobianMatchesFiniteDifferencesOfTheRightHandSide) {
  ClosedLoopOptions o = lqOptions();
  o.with_obstacle = true;
  const ClosedLoopSimulator sim(*model_, o);
  Eigen::VectorXd y(37);
  y.head(36) = model_->startState(3.0, 0.6, -2, -3) + 0.01 * Eigen::VectorXd::Random(36);
  y(36) = 3.0;  // the accumulated cost: the right-hand side does not depend on it
  const double c = kfb::makeGstObstacle(*model_).maxConstraint(y.head(36));
  ASSERT_TRUE(c > -0.5 && c < 0) << c;  // outside, where the penalty matters
  kfb::MultiStageSurrogate surrogate(36, 36);
  surrogate.addStage(kfb::KernelExpansion(kfb::Kernel::linear(), Eigen::MatrixXd::Identity(36, 36),
                                          2 * lqr_->p()));
  surrogate.addStage(kfb::KernelExpansion(kfb::Kernel::linearGaussian(0.05),
                                          y.head(36).transpose() + Eigen::RowVectorXd::Ones(36),
                                          Eigen::MatrixXd::Random(1, 36)));
  const kfb::LqrFeedbackLaw lqr_law(*lqr_);
  const kfb::SurrogateFeedbackLaw surrogate_law(surrogate, *model_);
  for (const kfb::FeedbackLaw* law : {static_cast<const kfb::FeedbackLaw*>(&lqr_law),
                                      static_cast<const kfb::FeedbackLaw*>(&surrogate_law)}) {
    const Eigen::MatrixXd analytic = sim.rightHandSideJacobian(*law, 0.7, y);
    const Eigen::MatrixXd numeric = kfb_test::numericJacobian(
        [&](const Eigen::VectorXd& z) { return sim.rightHandSide(*law, 0.7, z); }, y, 1e-6);
    EXPECT_EIGEN_NEAR(analytic, numeric, 1e-6 * (1 + numeric.cwiseAbs().maxCoeff()));
    EXPECT_EQ(analytic.col(36).cwiseAbs().maxCoeff(), 0.0);
  }
  EXPECT_THROW(sim.rightHandSide(lqr_law, 0, y.head(36)), kfb::InvalidArgument);
}

// The Krylov Newton solver (sparse LU of E − γA, Woodbury for the law's rank-2 term, GMRES)
// against the closed form, and against the dense solver for a nonlinear law with the penalty.
TEST_F(ClosedLoop, KrylovNewtonSolverMatchesTheClosedFormAndTheDenseSolver) {
  ClosedLoopOptions krylov = lqOptions(), dense = lqOptions();
  krylov.newton_solver = ClosedLoopOptions::NewtonSolver::kKrylov;
  dense.newton_solver = ClosedLoopOptions::NewtonSolver::kDense;
  const kfb::LqrFeedbackLaw lqr_law(*lqr_);
  const Eigen::VectorXd x0 = model_->startState(8, 4, 0, -10);
  const auto r = ClosedLoopSimulator(*model_, krylov).simulate(lqr_law, x0);
  const Eigen::MatrixXd acl = closedLoopMatrix();
  double worst = 0;
  for (Eigen::Index k = 0; k < r.t.size(); k += 50)
    worst = std::max(worst, (r.x.col(k) - (acl * r.t(k)).exp() * x0).norm() / x0.norm());
  EXPECT_LT(worst, 1e-6);
  // The loop is linear and the preconditioner inverts its Newton matrix exactly up to the change
  // of γ since the last setup, so GMRES needs about one iteration per Newton iteration.
  EXPECT_GT(r.linear_iterations, 0);
  EXPECT_LE(r.linear_iterations, 1.5 * r.nonlinear_iterations)
      << r.linear_iterations << " GMRES for " << r.nonlinear_iterations << " Newton iterations";

  // A law with a nonlinear (linear×Gaussian) stage, from a moving start that meets the penalty.
  krylov.with_obstacle = dense.with_obstacle = true;
  kfb::MultiStageSurrogate surrogate(36, 36);
  surrogate.addStage(kfb::KernelExpansion(kfb::Kernel::linear(), Eigen::MatrixXd::Identity(36, 36),
                                          2 * lqr_->p()));
  const Eigen::VectorXd start = model_->startState(6, 2, -6, -4);
  surrogate.addStage(kfb::KernelExpansion(kfb::Kernel::linearGaussian(0.05), start.transpose(),
                                          0.1 * Eigen::MatrixXd::Random(1, 36)));
  const kfb::SurrogateFeedbackLaw surrogate_law(surrogate, *model_);
  const auto with_krylov = ClosedLoopSimulator(*model_, krylov).simulate(surrogate_law, start);
  const auto with_dense = ClosedLoopSimulator(*model_, dense).simulate(surrogate_law, start);
  ASSERT_GT(with_dense.max_penetration, -0.5);  // close enough for the penalty to matter
  EXPECT_LT(kfb::l2Error(with_dense.x, with_krylov.x), 1e-6);
  EXPECT_NEAR(with_krylov.cost, with_dense.cost, 1e-6 * with_dense.cost);
  EXPECT_NEAR(with_krylov.max_penetration, with_dense.max_penetration, 1e-6);
  EXPECT_GT(with_krylov.jacobian_evaluations, 0);

  // A law without a Jacobian: the preconditioner leaves its term out, GMRES makes up for it.
  const Eigen::MatrixXd g = lqr_->gain();
  const kfb::FunctionFeedbackLaw lambda(model_->stateDim(), 2,
                                        [&g](const Eigen::Ref<const Eigen::VectorXd>& x,
                                             Eigen::Ref<Eigen::VectorXd> u) { u = -g * x; });
  krylov.with_obstacle = false;
  EXPECT_LT(kfb::l2Error(r.x, ClosedLoopSimulator(*model_, krylov).simulate(lambda, x0).x), 1e-7);
}

TEST(ClosedLoopOptions, AutoPicksTheDenseNewtonSolverOnlyForSmallModels) {
  ClosedLoopOptions o;
  const long small = ClosedLoopOptions::kDenseNewtonMaxStates, large = small + 1;
  EXPECT_EQ(o.newtonSolverFor(small), ClosedLoopOptions::NewtonSolver::kDense);
  EXPECT_EQ(o.newtonSolverFor(large), ClosedLoopOptions::NewtonSolver::kKrylov);
  o.newton_solver = ClosedLoopOptions::NewtonSolver::kDense;
  EXPECT_EQ(o.newtonSolverFor(large), ClosedLoopOptions::NewtonSolver::kDense);
  // The dense solver's (N + 1)² matrices dominate its memory; the Krylov solver's is linear in N.
  const double dense_bytes = o.memoryEstimate(1604, 22);
  o.newton_solver = ClosedLoopOptions::NewtonSolver::kKrylov;
  EXPECT_GT(dense_bytes - o.memoryEstimate(1604, 22), 0.9 * 5 * 8.0 * 1605 * 1605);
}

TEST_F(ClosedLoop, FailuresAreReportedWithTheirCause) {
  const kfb::LqrFeedbackLaw law(*lqr_);
  const Eigen::VectorXd x0 = model_->startState(8, 4, 0, 0);
  ClosedLoopOptions few = lqOptions();
  few.max_steps = 2;
  try {
    ClosedLoopSimulator(*model_, few).simulate(law, x0);
    FAIL() << "max_steps = 2 did not fail";
  } catch (const kfb::NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("closed_loop.max_steps = 2"), std::string::npos)
        << e.what();
  }
  // An exception from the law is rethrown as it is.
  struct LawFailure : std::runtime_error {
    using std::runtime_error::runtime_error;
  };
  const kfb::FunctionFeedbackLaw throwing(
      model_->stateDim(), 2,
      [](const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd>) {
        throw LawFailure("sensor offline");
      });
  EXPECT_THROW(ClosedLoopSimulator(*model_, lqOptions()).simulate(throwing, x0), LawFailure);
  // A law that returns NaN: CVODE retries, then gives up with its flag's name and the time.
  const kfb::FunctionFeedbackLaw nan_law(
      model_->stateDim(), 2,
      [](const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd> u) {
        u.setConstant(std::nan(""));
      });
  try {
    ClosedLoopSimulator(*model_, lqOptions()).simulate(nan_law, x0);
    FAIL() << "a NaN control did not fail";
  } catch (const kfb::NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("CV_"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("at t = "), std::string::npos) << e.what();
  }
  // A law that claims a Jacobian it does not give is an error, not a zero Newton matrix.
  struct ClaimsAJacobian : kfb::FunctionFeedbackLaw {
    using kfb::FunctionFeedbackLaw::FunctionFeedbackLaw;
    bool hasJacobian() const override { return true; }
  };
  const ClaimsAJacobian liar(model_->stateDim(), 2,
                             [&](const Eigen::Ref<const Eigen::VectorXd>& x,
                                 Eigen::Ref<Eigen::VectorXd> u) { u = -lqr_->gain() * x; });
  try {
    ClosedLoopSimulator(*model_, lqOptions()).simulate(liar, x0);
    FAIL() << "a law without the Jacobian it claims did not fail";
  } catch (const kfb::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("hasJacobian()"), std::string::npos) << e.what();
  }
  // Bad input.
  EXPECT_THROW(ClosedLoopSimulator(*model_, lqOptions()).simulate(law, Eigen::VectorXd::Ones(3)),
               kfb::InvalidArgument);
  const kfb::FunctionFeedbackLaw wrong(
      5, 2, [](const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd>) {});
  EXPECT_THROW(ClosedLoopSimulator(*model_, lqOptions()).simulate(wrong, x0), kfb::InvalidArgument);
  ClosedLoopOptions bad = lqOptions();
  bad.rel_tol = 0;
  try {
    ClosedLoopSimulator(*model_, bad);
    FAIL();
  } catch (const kfb::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("closed_loop.rel_tol"), std::string::npos);
  }
  bad = lqOptions();
  bad.horizon = 1.005;
  bad.output_step = 0.01;
  EXPECT_THROW(ClosedLoopSimulator(*model_, bad), kfb::InvalidArgument);
}

TEST(TrajectoryError, IsTheSpecsRelativeL2Error) {
  Eigen::MatrixXd ref(2, 3), x(2, 3);
  ref << 1, 2, 0, 0, 0, 2;  // Σ‖ref‖² = 9
  x << 1, 2, 0, 0, 3, 2;    // Σ‖Δ‖² = 9
  EXPECT_DOUBLE_EQ(kfb::l2Error(ref, x), 1.0);
  EXPECT_THROW(kfb::l2Error(ref, Eigen::MatrixXd(2, 2)), kfb::InvalidArgument);
  EXPECT_THROW(kfb::l2Error(Eigen::MatrixXd::Zero(2, 3), x), kfb::InvalidArgument);
}

}  // namespace
