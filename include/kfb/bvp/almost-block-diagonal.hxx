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
void AlmostBlockDiagonalSolverTpl<Scalar>::checkPivots(
    int i, const Eigen::Ref<const VectorXs>& pivots) const {
  const Scalar eps = std::numeric_limits<Scalar>::epsilon();
  const auto magnitude = pivots.cwiseAbs();
  const Scalar largest = magnitude.maxCoeff();
  // Singular to working precision: a pivot below the elimination's backward-error scale
  // n·eps·max. (100·n·eps, the bound before, is 8.6e-4 in float for n = 72: it flagged the
  // well-conditioned blocks of the GST problem, pivot ratios ~1e-3, as singular.)
  if (!(magnitude.minCoeff() > eps * Scalar(n_) * largest))
    throw NumericalError("ABD: singular at block " + std::to_string(i) + " (pivot ratio " +
                         internal::formatValue(magnitude.minCoeff() / largest) + ")");
}

template <typename Scalar>
void AlmostBlockDiagonalSolverTpl<Scalar>::reduceWindowLu(int i, MatrixXs& rows) {
  // Right-looking blocked elimination of the first n columns of the (n_a + n) × 2n block row,
  // with row pivoting; the swaps act on whole rows, so rows = P·[L U | coupling; L₂₁ carried].
  const int height = na_ + n_, width = 2 * n_, panel = 16;
  std::vector<int>& piv = pivots_[static_cast<std::size_t>(i)];
  piv.resize(static_cast<std::size_t>(n_));
  for (int k = 0; k < n_; k += panel) {
    const int b = std::min(panel, n_ - k);
    for (int j = k; j < k + b; ++j) {
      Eigen::Index p = 0;
      rows.col(j).tail(height - j).cwiseAbs().maxCoeff(&p);
      p += j;
      piv[static_cast<std::size_t>(j)] = static_cast<int>(p);
      if (p != j) rows.row(j).swap(rows.row(p));
      const Scalar pivot = rows(j, j);
      if (pivot == Scalar(0)) continue;  // reported by checkPivots
      rows.col(j).tail(height - j - 1) /= pivot;
      rows.block(j + 1, j + 1, height - j - 1, k + b - j - 1).noalias() -=
          rows.col(j).tail(height - j - 1) * rows.row(j).segment(j + 1, k + b - j - 1);
    }
    const int trailing = width - (k + b);
    auto upper = rows.block(k, k + b, b, trailing);
    rows.block(k, k, b, b).template triangularView<Eigen::UnitLower>().solveInPlace(upper);
    rows.block(k + b, k + b, height - k - b, trailing).noalias() -=
        rows.block(k + b, k, height - k - b, b) * upper;
  }
  checkPivots(i, rows.topLeftCorner(n_, n_).diagonal());
}

template <typename Scalar>
void AlmostBlockDiagonalSolverTpl<Scalar>::reserveWindows(MatrixXs& store, int rows, int windows) {
  const Eigen::Index cols = Eigen::Index(windows) * n_;
  if (store.rows() == rows && store.cols() >= cols) return;  // the columns beyond are unused
  store.resize(rows, cols);  // not zeroed: every block is written before it is read
#ifdef KFB_EXPLICIT_INSTANTIATION
  internal::adviseHugePages(store.data(), sizeof(Scalar) * std::size_t(store.size()));
#endif
}

template <typename Scalar>
void AlmostBlockDiagonalSolverTpl<Scalar>::factorize(const MatrixXs& left,
                                                     const std::vector<MatrixXs>& s,
                                                     const std::vector<MatrixXs>& r,
                                                     const MatrixXs& right) {
  if (r.size() != s.size()) throw InvalidArgument("ABD: inconsistent block sizes");
  begin(left, static_cast<int>(s.size()));
  for (std::size_t i = 0; i < s.size(); ++i) addBlockRow(s[i], r[i]);
  finish(right);
}

template <typename Scalar>
void AlmostBlockDiagonalSolverTpl<Scalar>::begin(const MatrixXs& left, int blocks) {
  if (blocks < 0 || left.rows() > left.cols())
    throw InvalidArgument("ABD: inconsistent block sizes");
  n_ = static_cast<int>(left.cols());
  na_ = static_cast<int>(left.rows());
  m_ = blocks;
  added_ = 0;
  factorized_ = false;
  reserveWindows(coupling_store_, n_, m_);
  const bool lu = method_ == AbdElimination::kPivotedLu;
  if (lu) {
    reserveWindows(lu_store_, na_ + n_, m_);
    pivots_.resize(m_);
    qr_.clear();
  } else {
    qr_.resize(m_);
    lu_store_.resize(0, 0);
    pivots_.clear();
  }
  carried_ = left;                             // n_a rows, in the current y_i columns
  window_.resize(na_ + n_, lu ? 2 * n_ : n_);  // LU: the whole block row [carried 0; S R]
  right_part_.resize(na_ + n_, lu ? 0 : n_);   // QR only: [0; R] reduced beside the window
}

template <typename Scalar>
void AlmostBlockDiagonalSolverTpl<Scalar>::addBlockRow(const Eigen::Ref<const MatrixXs>& s,
                                                       const Eigen::Ref<const MatrixXs>& r) {
  const int i = added_;
  if (i >= m_) throw InvalidArgument("ABD: more block rows than announced by begin()");
  if (s.rows() != n_ || s.cols() != n_ || r.rows() != n_ || r.cols() != n_)
    throw InvalidArgument("ABD: block " + std::to_string(i) + " is not n × n");
  if (method_ == AbdElimination::kPivotedLu) {
    window_.topLeftCorner(na_, n_) = carried_;
    window_.topRightCorner(na_, n_).setZero();
    window_.bottomLeftCorner(n_, n_) = s;
    window_.bottomRightCorner(n_, n_) = r;
    reduceWindowLu(i, window_);
    luBlock(i) = window_.leftCols(n_);
    couplingBlock(i) = window_.topRightCorner(n_, n_);
    carried_ = window_.bottomRightCorner(na_, n_);
  } else {
    window_ << carried_, s;
    right_part_.topRows(na_).setZero();
    right_part_.bottomRows(n_) = r;
    qr_[i].compute(window_);
    right_part_.applyOnTheLeft(qr_[i].householderQ().transpose());
    couplingBlock(i) = right_part_.topRows(n_);
    carried_ = right_part_.bottomRows(na_);
    checkPivots(i, qr_[i].matrixQR().diagonal());
  }
  ++added_;
}

template <typename Scalar>
void AlmostBlockDiagonalSolverTpl<Scalar>::finish(const MatrixXs& right) {
  if (added_ != m_)
    throw InvalidArgument("ABD: " + std::to_string(added_) + " block rows added, " +
                          std::to_string(m_) + " announced");
  if (right.cols() != n_ || na_ + right.rows() != n_)
    throw InvalidArgument("ABD: inconsistent block sizes");
  MatrixXs last(n_, n_);
  last << carried_, right;
  last_.compute(last);
  const Scalar rcond = last_.rcond();
  if (!(rcond > Scalar(100) * std::numeric_limits<Scalar>::epsilon()))
    throw NumericalError("ABD: singular at the right boundary block (rcond " +
                         internal::formatValue(rcond) + ")");
  factorized_ = true;
}

template <typename Scalar>
void AlmostBlockDiagonalSolverTpl<Scalar>::solveInPlace(Eigen::Ref<VectorXs> b) const {
  const int n = n_, na = na_;
  if (!factorized_) throw InvalidArgument("ABD: solve without a complete factorisation");
  if (b.size() != static_cast<Eigen::Index>(n) * (m_ + 1))
    throw InvalidArgument("ABD: right-hand side has the wrong length");
  const bool lu = method_ == AbdElimination::kPivotedLu;
  // Forward: replay the reductions. Row block i sits at offset na + i·n.
  VectorXs window(na + n);
  VectorXs carried = b.head(na);
  std::vector<VectorXs> top(m_);
  for (int i = 0; i < m_; ++i) {
    window << carried, b.segment(na + static_cast<Eigen::Index>(i) * n, n);
    if (lu) {
      const auto& piv = pivots_[static_cast<std::size_t>(i)];
      for (int j = 0; j < n; ++j) std::swap(window(j), window(piv[static_cast<std::size_t>(j)]));
      const auto f = luBlock(i);
      f.topRows(n).template triangularView<Eigen::UnitLower>().solveInPlace(window.head(n));
      window.tail(na).noalias() -= f.bottomRows(na) * window.head(n);
    } else {
      window.applyOnTheLeft(qr_[i].householderQ().transpose());
    }
    top[i] = window.head(n);
    carried = window.tail(na);
  }
  VectorXs last(n);
  last << carried, b.tail(n - na);
  b.segment(static_cast<Eigen::Index>(m_) * n, n) = last_.solve(last);
  for (int i = m_ - 1; i >= 0; --i) {
    const VectorXs rhs =
        top[i] - couplingBlock(i) * b.segment(static_cast<Eigen::Index>(i + 1) * n, n);
    auto x = b.segment(static_cast<Eigen::Index>(i) * n, n);
    if (lu)
      x = luBlock(i).topRows(n).template triangularView<Eigen::Upper>().solve(rhs);
    else
      x = qr_[i].matrixQR().topRows(n).template triangularView<Eigen::Upper>().solve(rhs);
  }
}

}  // namespace kfb
/// \endcond

#endif  // KFB_BVP_ALMOST_BLOCK_DIAGONAL_HXX_
