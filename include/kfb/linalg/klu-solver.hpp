// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_LINALG_KLU_SOLVER_HPP_
#define KFB_LINALG_KLU_SOLVER_HPP_

#include <memory>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace kfb {

/// \brief Sparse LU factorisation by SuiteSparse KLU (double, 32-bit indices), compiled into
/// `KernelFeedback::kfb` (the public header needs Eigen only).
///
/// The symbolic analysis (BTF + AMD ordering) is kept by analyzePattern() and reused by every
/// factorize() of a matrix with the same sparsity pattern — the Newton iterations of a BVP solve
/// refactorise many times on one mesh. KLU suits the circuit-like, block-structured matrices of
/// collocation; it is LGPL-2.1+ (see docs/using-from-cmake.md).
class KluSolver {
 public:
  using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

  KluSolver();
  ~KluSolver();
  KluSolver(KluSolver&&) noexcept;
  KluSolver& operator=(KluSolver&&) noexcept;
  KluSolver(const KluSolver&) = delete;
  KluSolver& operator=(const KluSolver&) = delete;

  /// \brief Symbolic analysis of a square matrix's pattern. \throws InvalidArgument, NumericalError
  void analyzePattern(const SparseMatrix& a);
  /// \brief Numeric factorisation; reuses the analysis if the pattern is the same as last time
  /// (else analyses again). \throws NumericalError naming the singular column.
  void factorize(const SparseMatrix& a);
  /// \brief analyzePattern() then factorize().
  void compute(const SparseMatrix& a) {
    analyzePattern(a);
    factorize(a);
  }
  /// \brief Solves A X = B in place. \param[in,out] b right-hand sides (n × k)
  void solveInPlace(Eigen::Ref<Eigen::MatrixXd> b) const;
  /// \brief x = A⁻¹ b. \param[in] b (size n)
  Eigen::VectorXd solve(const Eigen::Ref<const Eigen::VectorXd>& b) const;
  /// \brief KLU's cheap reciprocal pivot-growth condition estimate (min|u_ii| / max|u_ii|).
  double reciprocalPivotRatio() const;
  /// \brief How many numeric factorisations reused the last symbolic analysis.
  int reusedAnalyses() const;
  int rows() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kfb

#endif  // KFB_LINALG_KLU_SOLVER_HPP_
