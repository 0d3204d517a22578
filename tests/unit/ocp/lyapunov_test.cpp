// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/ocp/lyapunov.hpp"

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "kfb/errors.hpp"
#include "kfb_test/eigen-matchers.hpp"

namespace {

using kfb::LyapunovSolver;

// Second method: the Kronecker form (I ⊗ Fᵀ + Fᵀ ⊗ I) vec(X) = −vec(W), solved densely.
Eigen::MatrixXd kroneckerSolve(const Eigen::MatrixXd& f, const Eigen::MatrixXd& w) {
  const Eigen::Index n = f.rows();
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(n * n, n * n);
  const Eigen::MatrixXd ft = f.transpose();
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index k = 0; k < n; ++k) {
        big(j * n + i, j * n + k) += ft(i, k);  // (Fᵀ X)_{ij} = Σ_k Fᵀ_{ik} X_{kj}
        big(j * n + i, k * n + i) += f(k, j);   // (X F)_{ij}  = Σ_k X_{ik} F_{kj}
      }
  const Eigen::VectorXd rhs = -Eigen::Map<const Eigen::VectorXd>(w.data(), n * n);
  const Eigen::VectorXd vec = big.fullPivLu().solve(rhs);
  return Eigen::Map<const Eigen::MatrixXd>(vec.data(), n, n);
}

TEST(Lyapunov, MatchesKroneckerSolveForStableAndNonNormalF) {
  std::srand(7);
  const int n = 7;
  const Eigen::MatrixXd f = Eigen::MatrixXd::Random(n, n) - 3.0 * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd g = Eigen::MatrixXd::Random(n, n);
  const Eigen::MatrixXd w = g * g.transpose();
  const Eigen::MatrixXd x = LyapunovSolver::solve(f, w);
  EXPECT_EIGEN_NEAR(x, kroneckerSolve(f, w), 1e-10);
  EXPECT_EIGEN_NEAR(x, x.transpose(), 1e-14);
  EXPECT_LT((f.transpose() * x + x * f + w).norm(), 1e-11 * w.norm());
  // Non-symmetric right-hand side: no symmetrisation.
  const Eigen::MatrixXd w2 = Eigen::MatrixXd::Random(n, n);
  EXPECT_EIGEN_NEAR(LyapunovSolver::solve(f, w2), kroneckerSolve(f, w2), 1e-10);
}

TEST(Lyapunov, ScalarCaseIsClosedForm) {
  Eigen::MatrixXd f(1, 1), w(1, 1);
  f << -2.0;
  w << 3.0;
  EXPECT_NEAR(LyapunovSolver::solve(f, w)(0, 0), 0.75, 1e-15);  // 2·(−2)·x + 3 = 0
}

TEST(Lyapunov, SingularEquationIsReported) {
  Eigen::MatrixXd f(2, 2);
  f << 1, 0, 0, -1;  // λ_1 + λ_2 = 0
  EXPECT_THROW(LyapunovSolver::solve(f, Eigen::MatrixXd::Identity(2, 2)), kfb::NumericalError);
  EXPECT_THROW(LyapunovSolver::solve(f, Eigen::MatrixXd::Identity(3, 3)), kfb::InvalidArgument);
}

}  // namespace
