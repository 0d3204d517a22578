// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/ocp/penalized-pmp.hpp"

#include <gtest/gtest.h>
#include <Eigen/SparseLU>

#include "kfb/ocp/lqr.hpp"
#include "kfb_test/eigen-matchers.hpp"
#include "kfb_test/finite-difference.hpp"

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
