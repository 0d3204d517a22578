// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_BVP_ALMOST_BLOCK_DIAGONAL_HXX_
#define KFB_BVP_ALMOST_BLOCK_DIAGONAL_HXX_

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "kfb/errors.hpp"
#include "kfb/memory-advice.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
void AlmostBlockDiagonalSolverTpl<Scalar>::Sweep::checkPivots(
    int j, const Eigen::Ref<const VectorXs>& pivots) const {
  const Scalar eps = std::numeric_limits<Scalar>::epsilon();
  const auto magnitude = pivots.cwiseAbs();
  const Scalar largest = magnitude.maxCoeff();
  // Singular to working precision: a pivot below the elimination's backward-error scale
  // n·eps·max. (100·n·eps, the bound before, is 8.6e-4 in float for n = 72: it flagged the
  // well-conditioned blocks of the GST problem, pivot ratios ~1e-3, as singular.)
  if (!(magnitude.minCoeff() > eps * Scalar(n) * largest))
    throw NumericalError("ABD: singular at block " + std::to_string(block(j)) + " (pivot ratio " +
                         internal::formatValue(magnitude.minCoeff() / largest) + ")");
}

template <typename Scalar>
void AlmostBlockDiagonalSolverTpl<Scalar>::Sweep::reduceWindowLu(int j) {
  // Right-looking blocked elimination of the first n columns of the (carried + n) × 2n block
  // row, with row pivoting; the swaps act on whole rows, so window = P·[L U | coupling; L₂₁
  // carried].
  MatrixXs& rows = window;
  const int height = carried_rows + n, width = 2 * n, panel = 16;
  std::vector<int>& piv = pivots[static_cast<std::size_t>(j)];
  piv.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; k += panel) {
    const int b = std::min(panel, n - k);
    for (int c = k; c < k + b; ++c) {
      Eigen::Index p = 0;
      rows.col(c).tail(height - c).cwiseAbs().maxCoeff(&p);
      p += c;
      piv[static_cast<std::size_t>(c)] = static_cast<int>(p);
      if (p != c) rows.row(c).swap(rows.row(p));
      const Scalar pivot = rows(c, c);
      if (pivot == Scalar(0)) continue;  // reported by checkPivots
      rows.col(c).tail(height - c - 1) /= pivot;
      rows.block(c + 1, c + 1, height - c - 1, k + b - c - 1).noalias() -=
          rows.col(c).tail(height - c - 1) * rows.row(c).segment(c + 1, k + b - c - 1);
    }
    const int trailing = width - (k + b);
    auto upper = rows.block(k, k + b, b, trailing);
    rows.block(k, k, b, b).template triangularView<Eigen::UnitLower>().solveInPlace(upper);
    rows.block(k + b, k + b, height - k - b, trailing).noalias() -=
        rows.block(k + b, k, height - k - b, b) * upper;
  }
  checkPivots(j, rows.topLeftCorner(n, n).diagonal());
}

template <typename Scalar>
void AlmostBlockDiagonalSolverTpl<Scalar>::reserve(VectorXs& storage, Eigen::Index size) {
  if (storage.size() >= size) return;  // the numbers beyond are unused
  storage.resize(size);                // not zeroed: every block is written before it is read
#ifdef KFB_EXPLICIT_INSTANTIATION
  internal::adviseHugePages(storage.data(), sizeof(Scalar) * std::size_t(storage.size()));
#endif
}

template <typename Scalar>
void AlmostBlockDiagonalSolverTpl<Scalar>::Sweep::begin(const MatrixXs& boundary,
                                                        int count,
                                                        AbdElimination method,
                                                        Scalar* lu_storage,
                                                        Scalar* coupling_storage) {
  carried_rows = static_cast<int>(boundary.rows());
  windows = count;
  added = 0;
  lu = lu_storage;
  coupling = coupling_storage;
  const bool pivoted_lu = method == AbdElimination::kPivotedLu;
  if (pivoted_lu) {
    pivots.resize(static_cast<std::size_t>(windows));
    qr.clear();
  } else {
    qr.resize(static_cast<std::size_t>(windows));
    pivots.clear();
  }
  carried = boundary;                                       // in the columns of the first unknown
  window.resize(carried_rows + n, pivoted_lu ? 2 * n : n);  // LU: the block row [carried 0; S R]
  right_part.resize(carried_rows + n, pivoted_lu ? 0 : n);  // QR only: [0; R] beside the window
}

template <typename Scalar>
void AlmostBlockDiagonalSolverTpl<Scalar>::Sweep::add(const Eigen::Ref<const MatrixXs>& here,
                                                      const Eigen::Ref<const MatrixXs>& next,
                                                      AbdElimination method) {
  const int j = added, c = carried_rows;
  if (method == AbdElimination::kPivotedLu) {
    window.topLeftCorner(c, n) = carried;
    window.topRightCorner(c, n).setZero();
    window.bottomLeftCorner(n, n) = here;
    window.bottomRightCorner(n, n) = next;
    reduceWindowLu(j);
    luBlock(j) = window.leftCols(n);
    couplingBlock(j) = window.topRightCorner(n, n);
    carried = window.bottomRightCorner(c, n);
  } else {
    window.topRows(c) = carried;
    window.bottomRows(n) = here;
    right_part.topRows(c).setZero();
    right_part.bottomRows(n) = next;
    auto& qr_j = qr[static_cast<std::size_t>(j)];
    qr_j.compute(window);
    right_part.applyOnTheLeft(qr_j.householderQ().transpose());
    couplingBlock(j) = right_part.topRows(n);
    carried = right_part.bottomRows(c);
    checkPivots(j, qr_j.matrixQR().diagonal());
  }
  ++added;
}

template <typename Scalar>
typename AlmostBlockDiagonalSolverTpl<Scalar>::VectorXs
AlmostBlockDiagonalSolverTpl<Scalar>::Sweep::forward(const Eigen::Ref<const VectorXs>& b,
                                                     Eigen::Index first_row,
                                                     std::vector<VectorXs>& top,
                                                     AbdElimination method) const {
  // Block row i's right-hand side sits at first_row + i·n; the carried part starts as the
  // boundary rows' own.
  const int c = carried_rows;
  VectorXs carried_b = reversed ? VectorXs(b.tail(c)) : VectorXs(b.head(c));
  VectorXs rows(c + n);
  top.resize(static_cast<std::size_t>(windows));
  for (int j = 0; j < windows; ++j) {
    rows.head(c) = carried_b;
    rows.tail(n) = b.segment(first_row + Eigen::Index(block(j)) * n, n);
    if (method == AbdElimination::kPivotedLu) {
      const auto& piv = pivots[static_cast<std::size_t>(j)];
      for (int k = 0; k < n; ++k) std::swap(rows(k), rows(piv[static_cast<std::size_t>(k)]));
      const auto f = luBlock(j);
      f.topRows(n).template triangularView<Eigen::UnitLower>().solveInPlace(rows.head(n));
      rows.tail(c).noalias() -= f.bottomRows(c) * rows.head(n);
    } else {
      rows.applyOnTheLeft(qr[static_cast<std::size_t>(j)].householderQ().transpose());
    }
    top[static_cast<std::size_t>(j)] = rows.head(n);
    carried_b = rows.tail(c);
  }
  return carried_b;
}

template <typename Scalar>
void AlmostBlockDiagonalSolverTpl<Scalar>::Sweep::backward(Eigen::Ref<VectorXs> b,
                                                           const std::vector<VectorXs>& top,
                                                           AbdElimination method) const {
  for (int j = windows - 1; j >= 0; --j) {
    const VectorXs rhs =
        top[static_cast<std::size_t>(j)] - couplingBlock(j) * b.segment(unknown(j + 1), n);
    auto x = b.segment(unknown(j), n);
    if (method == AbdElimination::kPivotedLu)
      x = luBlock(j).topRows(n).template triangularView<Eigen::Upper>().solve(rhs);
    else
      x = qr[static_cast<std::size_t>(j)]
              .matrixQR()
              .topRows(n)
              .template triangularView<Eigen::Upper>()
              .solve(rhs);
  }
}

template <typename Scalar>
void AlmostBlockDiagonalSolverTpl<Scalar>::factorize(const MatrixXs& left,
                                                     const std::vector<MatrixXs>& s,
                                                     const std::vector<MatrixXs>& r,
                                                     const MatrixXs& right) {
  if (r.size() != s.size()) throw InvalidArgument("ABD: inconsistent block sizes");
  begin(left, right, static_cast<int>(s.size()));
  for (int i = 0; i < middle_; ++i) addBlockRow(i, s[std::size_t(i)], r[std::size_t(i)]);
  for (int i = m_ - 1; i >= middle_; --i) addBlockRow(i, s[std::size_t(i)], r[std::size_t(i)]);
  finish();
}

template <typename Scalar>
void AlmostBlockDiagonalSolverTpl<Scalar>::begin(const MatrixXs& left,
                                                 const MatrixXs& right,
                                                 int blocks) {
  if (blocks < 0 || left.rows() > left.cols() || right.cols() != left.cols() ||
      left.rows() + right.rows() != left.cols())
    throw InvalidArgument(
        "ABD: inconsistent block sizes (boundary blocks " + std::to_string(left.rows()) + " × " +
        std::to_string(left.cols()) + " and " + std::to_string(right.rows()) + " × " +
        std::to_string(right.cols()) + ", " + std::to_string(blocks) + " block rows)");
  n_ = static_cast<int>(left.cols());
  na_ = static_cast<int>(left.rows());
  m_ = blocks;
  middle_ = (blocks + 1) / 2;
  factorized_ = false;
  for (Sweep* sweep : {&left_, &right_}) {
    sweep->n = n_;
    sweep->last_block = m_ - 1;
  }
  left_.reversed = false;
  right_.reversed = true;
  const bool pivoted_lu = method_ == AbdElimination::kPivotedLu;
  const Eigen::Index left_lu = pivoted_lu ? Eigen::Index(middle_) * (na_ + n_) * n_ : 0;
  const Eigen::Index right_lu = pivoted_lu ? Eigen::Index(m_ - middle_) * (2 * n_ - na_) * n_ : 0;
  const Eigen::Index coupling_size = Eigen::Index(m_) * n_ * n_;
  reserve(storage_, coupling_size + left_lu + right_lu);
  Scalar* const coupling = storage_.data();
  Scalar* const lu = coupling + coupling_size;
  left_.begin(left, middle_, method_, lu, coupling);
  right_.begin(right, m_ - middle_, method_, lu + left_lu,
               coupling + Eigen::Index(middle_) * n_ * n_);
}

template <typename Scalar>
void AlmostBlockDiagonalSolverTpl<Scalar>::addBlockRow(int i,
                                                       const Eigen::Ref<const MatrixXs>& s,
                                                       const Eigen::Ref<const MatrixXs>& r) {
  if (i < 0 || i >= m_)
    throw InvalidArgument("ABD: block row " + std::to_string(i) + " outside [0, " +
                          std::to_string(m_) + ") announced by begin()");
  Sweep& sweep = i < middle_ ? left_ : right_;
  if (sweep.added == sweep.windows || sweep.block(sweep.added) != i)
    throw InvalidArgument("ABD: block row " + std::to_string(i) + " out of order: " +
                          (sweep.added == sweep.windows
                               ? std::string("its half is complete")
                               : "expected block row " + std::to_string(sweep.block(sweep.added))));
  if (s.rows() != n_ || s.cols() != n_ || r.rows() != n_ || r.cols() != n_)
    throw InvalidArgument("ABD: block " + std::to_string(i) + " is not n × n");
  // The right sweep eliminates y_{i+1}, the unknown R_i multiplies.
  if (sweep.reversed)
    sweep.add(r, s, method_);
  else
    sweep.add(s, r, method_);
}

template <typename Scalar>
void AlmostBlockDiagonalSolverTpl<Scalar>::finish() {
  const int added = left_.added + right_.added;
  if (added != m_)
    throw InvalidArgument("ABD: " + std::to_string(added) + " block rows added, " +
                          std::to_string(m_) + " announced");
  MatrixXs last(n_, n_);
  last.topRows(na_) = left_.carried;
  last.bottomRows(n_ - na_) = right_.carried;
  // Each sweep's carried rows have their own scale (products of a half horizon's windows), so the
  // rows are equilibrated before the LU and its condition estimate see them.
  middle_scale_ = last.rowwise().template lpNorm<Eigen::Infinity>();
  for (Eigen::Index k = 0; k < n_; ++k)
    middle_scale_(k) = middle_scale_(k) > Scalar(0) ? Scalar(1) / middle_scale_(k) : Scalar(1);
  last_.compute(middle_scale_.asDiagonal() * last);
  // Singular only below eps: where the sweeps meet, mid-horizon, the system is less well
  // conditioned than the one-sided sweep's last (float, the GST's LQ problem: rcond ~1e-5, which
  // the former bound 100·eps flagged); Newton's convergence judges the solves' accuracy.
  const Scalar rcond = last_.rcond();
  if (!(rcond > std::numeric_limits<Scalar>::epsilon()))
    throw NumericalError("ABD: singular where the sweeps meet, at block column " +
                         std::to_string(middle_) + " (rcond " + internal::formatValue(rcond) + ")");
  factorized_ = true;
}

template <typename Scalar>
void AlmostBlockDiagonalSolverTpl<Scalar>::solveInPlace(Eigen::Ref<VectorXs> b) const {
  if (!factorized_) throw InvalidArgument("ABD: solve without a complete factorisation");
  if (b.size() != static_cast<Eigen::Index>(n_) * (m_ + 1))
    throw InvalidArgument("ABD: right-hand side has the wrong length");
  // Both sweeps replay their reductions on the rows before any unknown overwrites them.
  std::vector<VectorXs> top_left, top_right;
  VectorXs last(n_);
  last.head(na_) = left_.forward(b, na_, top_left, method_);
  last.tail(n_ - na_) = right_.forward(b, na_, top_right, method_);
  b.segment(Eigen::Index(middle_) * n_, n_) = last_.solve(middle_scale_.cwiseProduct(last));
  left_.backward(b, top_left, method_);
  right_.backward(b, top_right, method_);
}

}  // namespace kfb
/// \endcond

#endif  // KFB_BVP_ALMOST_BLOCK_DIAGONAL_HXX_
