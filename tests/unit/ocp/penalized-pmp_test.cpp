// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/ocp/penalized-pmp.hpp"

#include <gtest/gtest.h>
#include <Eigen/SparseLU>

#include "kfb/bvp/collocation-solver.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/ocp/lqr.hpp"
#include "kfb_test/eigen-matchers.hpp"
#include "kfb_test/finite-difference.hpp"
#include "kfb_test/full-jacobian-only.hpp"

namespace {

using kfb::PenalizedPmpProblem;

TEST(PenalizedPmp, JacobianMatchesFiniteDifferencesNearTheObstacle) {
  const kfb::GstModel model;
  const PenalizedPmpProblem problem(model, true);
  Eigen::VectorXd w(problem.dim());
  w.head(model.stateDim()) = model.startState(5.0, 0.45, 0.3, -0.2);  // lower nodes near the ball
  w.tail(model.stateDim()) = Eigen::VectorXd::Random(model.stateDim());
  auto g_of = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd g(v.size());
    problem.rhs(0.0, v, g);
    return g;
  };
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> j;
  problem.jacobian(0.0, w, j);
  const Eigen::MatrixXd fd = kfb_test::numericJacobian(g_of, w, 1e-6);
  EXPECT_EIGEN_NEAR(Eigen::MatrixXd(j), fd, 1e-5 * std::max(1.0, fd.norm()));
  // The pattern is fixed: the obstacle-free problem has the same number of stored entries.
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> j_free;
  PenalizedPmpProblem(model, false).jacobian(0.0, w, j_free);
  EXPECT_EQ(j.nonZeros(), j_free.nonZeros());
}

TEST(PenalizedPmp, SplitJacobianAddsUpToTheFullJacobian) {
  // G₀ + Σ H_ab e_rows[a] e_cols[b]ᵀ must be jacobian(), which the test above checks against
  // finite differences; without the obstacle the varying block is empty.
  const kfb::GstModel model;
  const PenalizedPmpProblem problem(model, true);
  Eigen::VectorXd w(problem.dim());
  w.head(model.stateDim()) = model.startState(5.0, 0.45, 0.3, -0.2);
  w.tail(model.stateDim()) = Eigen::VectorXd::Random(model.stateDim());
  const auto& rows = problem.varyingJacobianRows();
  const auto& cols = problem.varyingJacobianCols();
  ASSERT_EQ(rows.size(), 2u * kfb::makeGstObstacle(model).numConstraints());
  ASSERT_EQ(cols.size(), rows.size());
  Eigen::MatrixXd h(rows.size(), cols.size());
  problem.varyingJacobian(0.0, w, h);
  EXPECT_GT(h.cwiseAbs().maxCoeff(), 1e-3);  // the start is near the ball: the penalty acts
  Eigen::MatrixXd assembled = problem.constantJacobian();
  for (std::size_t a = 0; a < rows.size(); ++a)
    for (std::size_t b = 0; b < cols.size(); ++b)
      assembled(rows[a], cols[b]) += h(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> j;
  problem.jacobian(0.0, w, j);
  EXPECT_EIGEN_NEAR(assembled, Eigen::MatrixXd(j), 1e-14 * Eigen::MatrixXd(j).norm());
  const PenalizedPmpProblem free(model, false);
  EXPECT_TRUE(free.varyingJacobianRows().empty());
  EXPECT_TRUE(free.varyingJacobianCols().empty());
}

TEST(PenalizedPmp, SplitJacobianAndBlockLuSolveAsTheGenericPathWithBlockQr) {
  // One penalised solve (β = 1, the first continuation step, from the LQ solution, a start that
  // runs into the ball) two ways: split Jacobian + row-pivoted block LU, and the full Jacobian
  // through 𝓜⁻¹ + block QR.
  const kfb::GstModel model;
  const Eigen::VectorXd x0 = model.startState(9, 0, 0, 0);
  const PenalizedPmpProblem free(model, false);
  PenalizedPmpProblem penalised(model, true);
  penalised.setPenaltyBeta(1);
  const Eigen::VectorXd mesh = kfb::gradedMesh(model.parameters().horizon, 61);
  kfb::CollocationOptions o;
  o.rel_tol = 1e-3;
  const auto lq = kfb::CollocationSolver<PenalizedPmpProblem>(free, free.boundaryConditions(x0), o)
                      .solve(mesh, Eigen::MatrixXd::Zero(free.dim(), mesh.size()));
  ASSERT_TRUE(lq.converged()) << lq.message;
  const auto split =
      kfb::CollocationSolver<PenalizedPmpProblem>(penalised, penalised.boundaryConditions(x0), o)
          .solve(lq);
  o.elimination = kfb::AbdElimination::kHouseholderQr;
  const kfb_test::FullJacobianOnly<PenalizedPmpProblem> generic{penalised};
  const auto full = kfb::CollocationSolver<kfb_test::FullJacobianOnly<PenalizedPmpProblem>>(
                        generic, penalised.boundaryConditions(x0), o)
                        .solve(lq);
  ASSERT_TRUE(split.converged()) << split.message;
  ASSERT_TRUE(full.converged()) << full.message;
  EXPECT_GT(split.newton_iterations, 2);  // the penalty makes it genuinely nonlinear
  EXPECT_EQ(split.newton_iterations, full.newton_iterations);
  ASSERT_EQ(split.t.size(), full.t.size());
  EXPECT_EIGEN_NEAR(split.y, full.y, 1e-9 * full.y.cwiseAbs().maxCoeff());
}

TEST(PenalizedPmp, LqrCostateIsAStationaryPoint) {
  // Along the LQR optimum p = 2Px; then λ = E⁻ᵀp and G(w) must equal 𝓜 d/dt w with
  // ẋ = (Ã − B̃K)x: check E ẋ = A x + D u* and Eᵀλ' = −Aᵀλ − 2Qx.
  const kfb::GstModel model;
  const kfb::Lqr lqr(model);
  const PenalizedPmpProblem problem(model, false);
  const int n = model.stateDim();
  const Eigen::VectorXd x = model.startState(8, 4, 0, -10);
  Eigen::SparseLU<Eigen::SparseMatrix<double, Eigen::ColMajor, int>> et;
  et.compute(model.E().transpose());
  Eigen::VectorXd w(2 * n);
  w << x, et.solve(lqr.valueGradient(x));
  Eigen::VectorXd g(2 * n);
  problem.rhs(0.0, w, g);
  const Eigen::MatrixXd f = lqr.aTilde() - lqr.bTilde() * lqr.gain();
  const Eigen::VectorXd xdot = f * x;
  EXPECT_EIGEN_NEAR(g.head(n), Eigen::VectorXd(model.E() * xdot), 1e-9 * g.norm());
  const Eigen::VectorXd pdot = 2 * lqr.p() * xdot;  // d/dt (2Px)
  EXPECT_EIGEN_NEAR(g.tail(n), pdot, 1e-8 * pdot.norm());
  EXPECT_EIGEN_NEAR(problem.control(w), lqr.control(x), 1e-10);
  EXPECT_EIGEN_NEAR(problem.costate(w), lqr.valueGradient(x), 1e-9);
}

}  // namespace
