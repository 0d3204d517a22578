// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/linalg/klu-solver.hpp"

#include <gtest/gtest.h>
#include <Eigen/SparseLU>

#include "kfb/errors.hpp"
#include "kfb_test/eigen-matchers.hpp"

namespace {

using kfb::KluSolver;
using Sparse = KluSolver::SparseMatrix;

// A nonsymmetric sparse matrix: a random banded pattern plus a dominant diagonal.
Sparse banded(int n, double diagonal, unsigned seed) {
  std::srand(seed);
  std::vector<Eigen::Triplet<double, int>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, diagonal);
    for (const int off : {-3, -1, 2, 5})
      if (i + off >= 0 && i + off < n)
        t.emplace_back(i, i + off, static_cast<double>(std::rand()) / RAND_MAX - 0.5);
  }
  Sparse a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

TEST(KluSolver, SolvesAndAgreesWithEigenSparseLU) {
  const Sparse a = banded(200, 4.0, 1);
  KluSolver klu;
  klu.compute(a);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(200, 3);
  Eigen::MatrixXd x = b;
  klu.solveInPlace(x);
  EXPECT_LT((a * x - b).norm(), 1e-12 * b.norm());
  Eigen::SparseLU<Sparse> lu(a);
  EXPECT_EIGEN_NEAR(x, Eigen::MatrixXd(lu.solve(b)), 1e-12);
  EXPECT_GT(klu.reciprocalPivotRatio(), 0.0);
}

TEST(KluSolver, ReusesTheSymbolicAnalysisForTheSamePattern) {
  Sparse a = banded(50, 4.0, 2);
  KluSolver klu;
  klu.analyzePattern(a);
  klu.factorize(a);
  EXPECT_EQ(klu.reusedAnalyses(), 1);
  a.coeffs() *= 2.0;  // same pattern, new values
  klu.factorize(a);
  EXPECT_EQ(klu.reusedAnalyses(), 2);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(50);
  EXPECT_LT((a * klu.solve(b) - b).norm(), 1e-12);
  klu.factorize(banded(60, 4.0, 3));  // new pattern: analysed again
  EXPECT_EQ(klu.reusedAnalyses(), 0);
  EXPECT_EQ(klu.rows(), 60);
}

TEST(KluSolver, SingularAndBadInputAreReported) {
  Sparse singular(3, 3);
  singular.insert(0, 0) = 1;
  singular.insert(1, 1) = 1;  // column 2 empty
  KluSolver klu;
  EXPECT_THROW(klu.compute(singular), kfb::NumericalError);
  EXPECT_THROW(klu.solve(Eigen::VectorXd::Ones(3)), kfb::NumericalError);  // no factorisation
  EXPECT_THROW(klu.compute(Sparse(3, 4)), kfb::InvalidArgument);
  Sparse with_nan = banded(5, 4.0, 4);
  with_nan.coeffRef(2, 2) = NAN;
  EXPECT_THROW(klu.compute(with_nan), kfb::InvalidArgument);
  klu.compute(banded(5, 4.0, 4));
  EXPECT_THROW(klu.solve(Eigen::VectorXd::Ones(4)), kfb::InvalidArgument);
}

}  // namespace
