// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_BVP_BVP_SOLUTION_HXX_
#define KFB_BVP_BVP_SOLUTION_HXX_

#include <algorithm>
#include <cmath>

#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

inline const char* toString(BvpStatus status) {
  switch (status) {
    case BvpStatus::kConverged:
      return "converged";
    case BvpStatus::kMaxNodes:
      return "max_nodes";
    case BvpStatus::kSingular:
      return "singular";
    case BvpStatus::kNotConverged:
      return "not_converged";
  }
  return "unknown";
}

template <typename Scalar>
Eigen::Index BvpSolutionTpl<Scalar>::intervalOf(Scalar tau) const {
  const Scalar* begin = t.data();
  const Scalar* end = t.data() + t.size();
  const Eigen::Index k = std::upper_bound(begin, end, tau) - begin - 1;
  return std::clamp<Eigen::Index>(k, 0, t.size() - 2);
}

template <typename Scalar>
typename BvpSolutionTpl<Scalar>::VectorXs BvpSolutionTpl<Scalar>::evaluate(Scalar tau) const {
  tau = std::clamp(tau, t(0), t(t.size() - 1));
  const Eigen::Index i = intervalOf(tau);
  const Scalar h = t(i + 1) - t(i);
  const Scalar s = (tau - t(i)) / h;
  // Cubic Hermite basis on [0, 1].
  const Scalar h00 = (Scalar(1) + Scalar(2) * s) * (Scalar(1) - s) * (Scalar(1) - s);
  const Scalar h10 = s * (Scalar(1) - s) * (Scalar(1) - s);
  const Scalar h01 = s * s * (Scalar(3) - Scalar(2) * s);
  const Scalar h11 = s * s * (s - Scalar(1));
  VectorXs value =
      h00 * y.col(i) + (h * h10) * dy.col(i) + h01 * y.col(i + 1) + (h * h11) * dy.col(i + 1);
  if (y_mid.cols() == t.size() - 1)
    value += (Scalar(16) * s * s * (Scalar(1) - s) * (Scalar(1) - s)) * midpointBump(i);
  return value;
}

template <typename Scalar>
typename BvpSolutionTpl<Scalar>::VectorXs BvpSolutionTpl<Scalar>::midpointBump(
    Eigen::Index i) const {
  // y_mid − cubic(½): the cubic Hermite at s = ½ is (y_i + y_{i+1})/2 + h(z'_i − z'_{i+1})/8.
  const Scalar h = t(i + 1) - t(i);
  return y_mid.col(i) - Scalar(0.5) * (y.col(i) + y.col(i + 1)) -
         (h / Scalar(8)) * (dy.col(i) - dy.col(i + 1));
}

template <typename Scalar>
typename BvpSolutionTpl<Scalar>::VectorXs BvpSolutionTpl<Scalar>::evaluateDerivative(
    Scalar tau) const {
  tau = std::clamp(tau, t(0), t(t.size() - 1));
  const Eigen::Index i = intervalOf(tau);
  const Scalar h = t(i + 1) - t(i);
  const Scalar s = (tau - t(i)) / h;
  const Scalar d00 = Scalar(6) * s * (s - Scalar(1)) / h;
  const Scalar d10 = (Scalar(1) - s) * (Scalar(1) - Scalar(3) * s);
  const Scalar d01 = -d00;
  const Scalar d11 = s * (Scalar(3) * s - Scalar(2));
  VectorXs slope = d00 * y.col(i) + d10 * dy.col(i) + d01 * y.col(i + 1) + d11 * dy.col(i + 1);
  if (y_mid.cols() == t.size() - 1)
    slope += (Scalar(32) * s * (Scalar(1) - s) * (Scalar(1) - Scalar(2) * s) / h) * midpointBump(i);
  return slope;
}

template <typename Scalar>
typename BvpSolutionTpl<Scalar>::MatrixXs BvpSolutionTpl<Scalar>::evaluate(
    const VectorXs& times) const {
  MatrixXs out(y.rows(), times.size());
  for (Eigen::Index k = 0; k < times.size(); ++k) out.col(k) = evaluate(times(k));
  return out;
}

template <typename Scalar>
BvpSolutionTpl<Scalar> BvpSolutionTpl<Scalar>::tailFrom(Scalar t0) const {
  const Scalar end = t(t.size() - 1);
  if (!(t0 >= t(0) && t0 < end))
    internal::throwOutOfRange(
        "tailFrom t0", t0,
        "in [" + internal::formatValue(t(0)) + ", " + internal::formatValue(end) + ")");
  const bool has_mid = y_mid.cols() == t.size() - 1;
  const bool has_errors = error_estimate.size() == t.size() - 1;
  Eigen::Index first = intervalOf(t0) + 1;  // the first node after t0
  // t0 on a node (up to rounding): that node becomes the start, no interval is cut.
  const Scalar tiny = Scalar(1e-12) * (std::abs(end) + Scalar(1));
  const bool on_node = t(first) - t0 <= tiny && first + 1 < t.size();
  if (on_node) ++first;
  const Eigen::Index kept = t.size() - first;  // nodes after the new start
  BvpSolutionTpl out = *this;
  out.t.resize(kept + 1);
  out.t << Scalar(0), t.tail(kept).array() - t0;
  out.y.resize(y.rows(), kept + 1);
  out.dy.resize(dy.rows(), kept + 1);
  if (on_node) {
    out.y << y.col(first - 1), y.rightCols(kept);
    out.dy << dy.col(first - 1), dy.rightCols(kept);
  } else {
    out.y << evaluate(t0), y.rightCols(kept);
    out.dy << evaluateDerivative(t0), dy.rightCols(kept);
  }
  // The intervals kept are the last `kept` ones, the first of them cut unless t0 is on a node.
  if (has_mid) {
    out.y_mid = y_mid.rightCols(kept);
    if (!on_node) out.y_mid.col(0) = evaluate((t0 + t(first)) / Scalar(2));
  }
  if (has_errors) {
    out.error_estimate = error_estimate.tail(kept);
    out.max_error_estimate = out.error_estimate.maxCoeff();
  }
  return out;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_BVP_BVP_SOLUTION_HXX_
