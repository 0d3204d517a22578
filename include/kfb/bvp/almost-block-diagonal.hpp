// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_BVP_ALMOST_BLOCK_DIAGONAL_HPP_
#define KFB_BVP_ALMOST_BLOCK_DIAGONAL_HPP_

#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/QR>

#include "kfb/bvp/fwd.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief How AlmostBlockDiagonalSolverTpl reduces each window (see there).
enum class AbdElimination {
  kPivotedLu,     ///< Gaussian elimination with row pivoting in the window (default, faster)
  kHouseholderQr  ///< Householder QR of the window (backward stable under any row scaling)
};

/// \brief Structured solver of the almost-block-diagonal (ABD) Newton system of a collocation
/// method with separated boundary conditions,
///
///     [ B_a                    ] [y_0]   [r_a]
///     [ S_0  R_0               ] [y_1]   [r_0]
///     [      S_1  R_1          ] [ ⋮ ] = [ ⋮ ]
///     [           ⋱    ⋱       ] [   ]   [   ]
///     [          S_{M−1} R_{M−1}] [   ]   [r_{M−1}]
///     [                   B_b  ] [y_M]   [r_b]
///
/// with B_a n_a × n, S_i, R_i n × n, B_b n_b × n, n_a + n_b = n. Block elimination confined to a
/// sliding window: at step i the n_a rows carried over from step i−1 and the n rows of block row i
/// are reduced on the y_i columns; n rows become final, n_a rows (now only in the y_{i+1} columns)
/// move on, and the last carried rows with B_b form an n × n system. No fill outside the blocks,
/// O(M n³) flops and O(M n²) memory (docs/math/bvp-collocation.md §2). Two reductions:
/// - AbdElimination::kPivotedLu (default): Gaussian elimination with row pivoting over the window's
///   n_a + n rows (as SOLVEBLOK/COLROW and bvp4c's sparse LU), about half the flops of QR;
/// - AbdElimination::kHouseholderQr: Householder QR of the window, backward stable whatever the
///   row scaling.
template <typename Scalar_>
class AlmostBlockDiagonalSolverTpl {
 public:
  using Scalar = Scalar_;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  explicit AlmostBlockDiagonalSolverTpl(AbdElimination method = AbdElimination::kPivotedLu)
      : method_(method) {}

  /// \brief Factorises. \param[in] left the left boundary block \param[in] s S_i and
  /// \param[in] r R_i (M each, n × n) \param[in] right the right boundary block
  /// \throws InvalidArgument for inconsistent sizes; NumericalError if the system is singular
  /// (with the block and the ratio of pivots that revealed it).
  void factorize(const MatrixXs& left,
                 const std::vector<MatrixXs>& s,
                 const std::vector<MatrixXs>& r,
                 const MatrixXs& right);

  /// \name Streaming factorisation
  /// The same factorisation, block row by block row, so that a caller assembling S_i, R_i need
  /// not keep them: begin(), then addBlockRow() for i = 0 … M−1, then finish(). Throws as
  /// factorize(); after a throw the solver holds no usable factorisation until the next begin().
  /// \{
  void begin(const MatrixXs& left, int blocks);
  void addBlockRow(const Eigen::Ref<const MatrixXs>& s, const Eigen::Ref<const MatrixXs>& r);
  void finish(const MatrixXs& right);
  /// \}
  /// \brief Solves in place; rows ordered [r_a; r_0; …; r_{M−1}; r_b], unknowns [y_0; …; y_M].
  void solveInPlace(Eigen::Ref<VectorXs> b) const;

  AbdElimination method() const { return method_; }

 private:
  void reduceWindowLu(int i, MatrixXs& rows);
  void checkPivots(int i, const Eigen::Ref<const VectorXs>& pivots) const;
  /// Makes `store` hold `windows` blocks of rows × n_, keeping it when it is large enough.
  void reserveWindows(MatrixXs& store, int rows, int windows);
  auto luBlock(int i) { return lu_store_.middleCols(Eigen::Index(i) * n_, n_); }
  auto luBlock(int i) const { return lu_store_.middleCols(Eigen::Index(i) * n_, n_); }
  auto couplingBlock(int i) { return coupling_store_.middleCols(Eigen::Index(i) * n_, n_); }
  auto couplingBlock(int i) const { return coupling_store_.middleCols(Eigen::Index(i) * n_, n_); }

  AbdElimination method_;
  int n_ = 0, na_ = 0, m_ = 0, added_ = 0;
  bool factorized_ = false;
  MatrixXs carried_, window_, right_part_;  // streaming state and scratch
  std::vector<Eigen::HouseholderQR<MatrixXs>> qr_;
  std::vector<std::vector<int>> pivots_;  // per window: row transpositions, as LAPACK's getrf
  // The windows' factors side by side, in storage kept across factorisations (the continuation
  // and the Newton iterations refactorise on meshes of similar size) and backed by huge pages:
  // fresh 4 KB pages cost a fault each on first touch, which was most of a first solve's extra
  // time (docs/math/bvp-collocation.md, cold solves).
  MatrixXs lu_store_;        // (n_a + n) × n per window: L (unit lower) and U of the y_i columns
  MatrixXs coupling_store_;  // n × n per window: the top n rows of the reduced [0; R_i]
  Eigen::PartialPivLU<MatrixXs> last_;
};

}  // namespace kfb

#include "kfb/bvp/almost-block-diagonal.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::AlmostBlockDiagonalSolverTpl)

#endif  // KFB_BVP_ALMOST_BLOCK_DIAGONAL_HPP_
