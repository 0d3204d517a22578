// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/ocp/riccati.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "kfb/errors.hpp"
#include "kfb/ocp/lyapunov.hpp"
#include "kfb_test/eigen-matchers.hpp"

namespace {

using kfb::CareSolver;
using Matrix = Eigen::MatrixXd;

Matrix scalar(double v) { return Matrix::Constant(1, 1, v); }

TEST(Care, ScalarCaseIsClosedForm) {
  // 2ap − p²b²/r + q = 0, stabilising root p = r(a + √(a² + b²q/r))/b².
  const double a = 1.0, b = 2.0, q = 3.0, r = 0.5;
  const auto sol = CareSolver::solve(scalar(a), scalar(b), scalar(q), scalar(r));
  EXPECT_NEAR(sol.P(0, 0), r * (a + std::sqrt(a * a + b * b * q / r)) / (b * b), 1e-14);
  EXPECT_LT(sol.spectral_abscissa, 0);
}

TEST(Care, DoubleIntegratorIsClosedForm) {
  // A = [[0, 1], [0, 0]], B = e₂, Q = I, R = 1: P = [[√3, 1], [1, √3]].
  Matrix a(2, 2), b(2, 1);
  a << 0, 1, 0, 0;
  b << 0, 1;
  const auto sol = CareSolver::solve(a, b, Matrix::Identity(2, 2), scalar(1));
  Matrix expected(2, 2);
  expected << std::sqrt(3.0), 1, 1, std::sqrt(3.0);
  EXPECT_EIGEN_NEAR(sol.P, expected, 1e-13);
  EXPECT_LT(sol.relative_residual, 1e-14);
}

// Infinite-horizon cost x0ᵀ X x0 of an arbitrary stabilising gain K, by its Lyapunov equation.
Matrix costOfGain(
    const Matrix& a, const Matrix& b, const Matrix& q, const Matrix& r, const Matrix& k) {
  return kfb::LyapunovSolver::solve(a - b * k, q + k.transpose() * r * k);
}

TEST(Care, SolutionIsOptimalAmongPerturbedGains) {
  // Independent check of optimality: every other stabilising gain costs more, for every x0.
  std::srand(3);
  const int n = 8, m = 2;
  const Matrix a = Matrix::Random(n, n);  // unstable in general
  const Matrix b = Matrix::Random(n, m);
  const Matrix gq = Matrix::Random(n, n);
  const Matrix q = gq * gq.transpose() + 0.1 * Matrix::Identity(n, n);
  const Matrix r = Matrix::Identity(m, m) * 0.3;
  const auto sol = CareSolver::solve(a, b, q, r);
  EXPECT_LT(sol.relative_residual, 1e-12);
  EXPECT_LT(sol.spectral_abscissa, 0);
  const Matrix k_opt = r.llt().solve(b.transpose() * sol.P);
  EXPECT_EIGEN_NEAR(costOfGain(a, b, q, r, k_opt), sol.P, 1e-8 * sol.P.norm());
  for (int trial = 0; trial < 5; ++trial) {
    const Matrix k = k_opt + 1e-2 * Matrix::Random(m, n);
    const Matrix diff = costOfGain(a, b, q, r, k) - sol.P;  // must be positive semidefinite
    Eigen::SelfAdjointEigenSolver<Matrix> eig(0.5 * (diff + diff.transpose()));
    EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-9 * sol.P.norm()) << "trial " << trial;
    EXPECT_GT(eig.eigenvalues().maxCoeff(), 0.0);
  }
}

TEST(Care, BadInputIsRejected) {
  const Matrix a = Matrix::Identity(2, 2);
  const Matrix b = Matrix::Ones(2, 1);
  const Matrix q = Matrix::Identity(2, 2);
  EXPECT_THROW(CareSolver::solve(a, b, q, scalar(-1)), kfb::InvalidArgument);  // R not SPD
  EXPECT_THROW(CareSolver::solve(a, b, q, Matrix::Identity(2, 2)), kfb::InvalidArgument);
  Matrix q_bad = q;
  q_bad(0, 1) = 1;
  EXPECT_THROW(CareSolver::solve(a, b, q_bad, scalar(1)), kfb::InvalidArgument);  // not symmetric
  EXPECT_THROW(CareSolver::solve(a, b, -q, scalar(1)), kfb::InvalidArgument);     // not PSD
  Matrix a_nan = a;
  a_nan(1, 1) = NAN;
  EXPECT_THROW(CareSolver::solve(a_nan, b, q, scalar(1)), kfb::InvalidArgument);
}

TEST(Care, UnstabilisableSystemIsReported) {
  // ẋ = x with no control input: no stabilising solution exists.
  EXPECT_THROW(CareSolver::solve(scalar(1), scalar(0), scalar(1), scalar(1)), kfb::NumericalError);
}

}  // namespace
