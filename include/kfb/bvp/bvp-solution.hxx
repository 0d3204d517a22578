// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_BVP_BVP_SOLUTION_HXX_
#define KFB_BVP_BVP_SOLUTION_HXX_

#include <algorithm>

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

}  // namespace kfb
/// \endcond

#endif  // KFB_BVP_BVP_SOLUTION_HXX_
