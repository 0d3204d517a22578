// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_BVP_ALMOST_BLOCK_DIAGONAL_HPP_
#define KFB_BVP_ALMOST_BLOCK_DIAGONAL_HPP_

#include <cstddef>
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
/// sliding window, in two sweeps that meet in the middle block column k = ⌈M/2⌉:
/// - from the left over block rows 0 … k−1: at step i the n_a rows carried over from step i−1
///   (first B_a) and the n rows of block row i are reduced on the y_i columns; n rows become
///   final, n_a rows (now only in the y_{i+1} columns) move on;
/// - from the right over block rows M−1 … k, the same on the reversed system: the n_b rows
///   carried (first B_b) and block row i are reduced on the y_{i+1} columns, n_b rows move on
///   into the y_i columns;
/// - the two sweeps' last carried rows, n_a + n_b = n of them in the y_k columns, form an n × n
///   system.
/// No fill outside the blocks, O(M n³) flops and O(M n²) memory (docs/math/bvp-collocation.md
/// §2). The two sweeps share nothing until the end, so a caller may assemble and feed the two
/// halves from two threads (the formulas of CollocationSolver do, with `threads`); the result is
/// the same bit for bit however they are fed. Two reductions of a window:
/// - AbdElimination::kPivotedLu (default): Gaussian elimination with row pivoting over the window's
///   carried + n rows (as SOLVEBLOK/COLROW and bvp4c's sparse LU), about half the flops of QR;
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
  /// not keep them: begin(), then addBlockRow(i, …) for i = 0 … middle()−1 in increasing order and
  /// for i = M−1 … middle() in decreasing order — the two halves in any interleaving, also from
  /// two threads at once (one per half) — then finish(). Throws as factorize(); after a throw the
  /// solver holds no usable factorisation until the next begin().
  /// \{
  void begin(const MatrixXs& left, const MatrixXs& right, int blocks);
  /// The first block row of the right sweep, ⌈M/2⌉.
  int middle() const { return middle_; }
  void addBlockRow(int i, const Eigen::Ref<const MatrixXs>& s, const Eigen::Ref<const MatrixXs>& r);
  void finish();
  /// \}
  /// \brief Solves in place; rows ordered [r_a; r_0; …; r_{M−1}; r_b], unknowns [y_0; …; y_M].
  void solveInPlace(Eigen::Ref<VectorXs> b) const;

  AbdElimination method() const { return method_; }
  /// \brief The bytes of factor storage held (kept across factorisations; it only grows).
  std::size_t storageBytes() const { return sizeof(Scalar) * std::size_t(storage_.size()); }
  /// \brief The elimination of the factorisations from the next begin() or factorize() on; the
  /// storage is kept (a solver reused for another method, as a collocation workspace is).
  void setMethod(AbdElimination method) {
    method_ = method;
    factorized_ = false;
  }

 private:
  /// One sweep: the rows it carries (first its boundary block) and the windows it has reduced,
  /// window j being block row j (left sweep) or M−1−j (right sweep).
  struct Sweep {
    int n = 0, carried_rows = 0, windows = 0, added = 0;
    bool reversed = false;                 // the right sweep
    int last_block = 0;                    // M − 1, for the right sweep's block numbering
    MatrixXs carried, window, right_part;  // streaming state and scratch
    std::vector<Eigen::HouseholderQR<MatrixXs>> qr;
    std::vector<std::vector<int>> pivots;  // per window: row transpositions, as LAPACK's getrf
    // The windows' factors, in the solver's storage (see there).
    Scalar* lu = nullptr;        // (carried + n) × n per window: L (unit lower) and U
    Scalar* coupling = nullptr;  // n × n per window: the top n rows of the reduced other block

    int block(int j) const { return reversed ? last_block - j : j; }
    /// The offset of the unknown window j eliminates, y_j or y_{M−j}.
    Eigen::Index unknown(int j) const {
      return Eigen::Index(reversed ? last_block + 1 - j : j) * n;
    }
    Eigen::Index luSize() const { return Eigen::Index(carried_rows + n) * n; }
    Eigen::Map<MatrixXs> luBlock(int j) { return {lu + j * luSize(), carried_rows + n, n}; }
    Eigen::Map<const MatrixXs> luBlock(int j) const {
      return {lu + j * luSize(), carried_rows + n, n};
    }
    Eigen::Map<MatrixXs> couplingBlock(int j) { return {coupling + Eigen::Index(j) * n * n, n, n}; }
    Eigen::Map<const MatrixXs> couplingBlock(int j) const {
      return {coupling + Eigen::Index(j) * n * n, n, n};
    }

    /// Takes `lu` (LU only) and `coupling` as its windows' storage.
    void begin(const MatrixXs& boundary,
               int windows,
               AbdElimination method,
               Scalar* lu_storage,
               Scalar* coupling_storage);
    /// Reduces the next window: `here` multiplies the unknown it eliminates, `next` the other.
    void add(const Eigen::Ref<const MatrixXs>& here,
             const Eigen::Ref<const MatrixXs>& next,
             AbdElimination method);
    void reduceWindowLu(int j);
    void checkPivots(int j, const Eigen::Ref<const VectorXs>& pivots) const;
    /// Replays the reductions on b's block rows; returns the carried part, keeps the final rows.
    VectorXs forward(const Eigen::Ref<const VectorXs>& b,
                     Eigen::Index first_row,
                     std::vector<VectorXs>& top,
                     AbdElimination method) const;
    /// Back substitution from the meeting unknown y_k outwards.
    void backward(Eigen::Ref<VectorXs> b,
                  const std::vector<VectorXs>& top,
                  AbdElimination method) const;
  };

  /// Makes `storage` hold at least `size` numbers, keeping it when it is large enough.
  static void reserve(VectorXs& storage, Eigen::Index size);

  AbdElimination method_;
  int n_ = 0, na_ = 0, m_ = 0, middle_ = 0;
  bool factorized_ = false;
  Sweep left_, right_;
  // Both sweeps' factors in one block of storage (the coupling blocks, then the LU factors), kept
  // across factorisations (the Newton iterations refactorise on one mesh; a CollocationWorkspace
  // carries it across solves) and backed by huge pages: fresh 4 KB pages cost a fault each on
  // first touch, most of a first solve's extra time (docs/math/bvp-collocation.md, cold solves).
  // One block faults less than two (x0,2: 5 400 → 3 400–3 900 faults), and with the workspace
  // it is allocated once per open-loop solve, so passing the 32 MB beyond which glibc's default
  // settings map each allocation afresh (x0,2's 488 nodes: 50 MB) no longer costs every β step.
  VectorXs storage_;
  VectorXs middle_scale_;  // the middle system's row equilibration
  Eigen::PartialPivLU<MatrixXs> last_;
};

}  // namespace kfb

#include "kfb/bvp/almost-block-diagonal.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::AlmostBlockDiagonalSolverTpl)

#endif  // KFB_BVP_ALMOST_BLOCK_DIAGONAL_HPP_
