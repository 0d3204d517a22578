// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_BVP_ALMOST_BLOCK_DIAGONAL_HXX_
#define KFB_BVP_ALMOST_BLOCK_DIAGONAL_HXX_

#include <cmath>
#include <limits>
#include <string>

#include "kfb/errors.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
void AlmostBlockDiagonalSolverTpl<Scalar>::factorize(const MatrixXs& left,
                                                     const std::vector<MatrixXs>& s,
                                                     const std::vector<MatrixXs>& r,
                                                     const MatrixXs& right) {
  n_ = static_cast<int>(left.cols());
  na_ = static_cast<int>(left.rows());
  m_ = static_cast<int>(s.size());
  if (r.size() != s.size() || right.cols() != n_ || left.rows() + right.rows() != n_)
    throw InvalidArgument("ABD: inconsistent block sizes");
  qr_.resize(m_);
  coupling_.resize(m_);
  const Scalar eps = std::numeric_limits<Scalar>::epsilon();
  MatrixXs carried = left;  // n_a rows, in the current y_i columns
  MatrixXs window(na_ + n_, n_), right_part(na_ + n_, n_);
  for (int i = 0; i < m_; ++i) {
    if (s[i].rows() != n_ || s[i].cols() != n_ || r[i].rows() != n_ || r[i].cols() != n_)
      throw InvalidArgument("ABD: block " + std::to_string(i) + " is not n × n");
    window << carried, s[i];
    right_part.topRows(na_).setZero();
    right_part.bottomRows(n_) = r[i];
    qr_[i].compute(window);
    right_part.applyOnTheLeft(qr_[i].householderQ().transpose());
    coupling_[i] = right_part.topRows(n_);
    carried = right_part.bottomRows(na_);
    const auto diag = qr_[i].matrixQR().diagonal().cwiseAbs();
    const Scalar largest = diag.maxCoeff();
    if (!(diag.minCoeff() > Scalar(100) * eps * Scalar(n_) * largest))
      throw NumericalError("ABD: singular at block " + std::to_string(i) + " (pivot ratio " +
                           internal::formatValue(diag.minCoeff() / largest) + ")");
  }
  MatrixXs last(n_, n_);
  last << carried, right;
  last_.compute(last);
  const Scalar rcond = last_.rcond();
  if (!(rcond > Scalar(100) * eps))
    throw NumericalError("ABD: singular at the right boundary block (rcond " +
                         internal::formatValue(rcond) + ")");
}

template <typename Scalar>
void AlmostBlockDiagonalSolverTpl<Scalar>::solveInPlace(Eigen::Ref<VectorXs> b) const {
  const int n = n_, na = na_;
  if (b.size() != static_cast<Eigen::Index>(n) * (m_ + 1))
    throw InvalidArgument("ABD: right-hand side has the wrong length");
  // Forward: replay the orthogonal reductions. Row block i sits at offset na + i·n.
  VectorXs window(na + n);
  VectorXs carried = b.head(na);
  std::vector<VectorXs> top(m_);
  for (int i = 0; i < m_; ++i) {
    window << carried, b.segment(na + static_cast<Eigen::Index>(i) * n, n);
    window.applyOnTheLeft(qr_[i].householderQ().transpose());
    top[i] = window.head(n);
    carried = window.tail(na);
  }
  VectorXs last(n);
  last << carried, b.tail(n - na);
  b.segment(static_cast<Eigen::Index>(m_) * n, n) = last_.solve(last);
  for (int i = m_ - 1; i >= 0; --i) {
    const VectorXs rhs = top[i] - coupling_[i] * b.segment(static_cast<Eigen::Index>(i + 1) * n, n);
    b.segment(static_cast<Eigen::Index>(i) * n, n) =
        qr_[i].matrixQR().topRows(n).template triangularView<Eigen::Upper>().solve(rhs);
  }
}

}  // namespace kfb
/// \endcond

#endif  // KFB_BVP_ALMOST_BLOCK_DIAGONAL_HXX_
