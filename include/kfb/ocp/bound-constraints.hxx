// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_BOUND_CONSTRAINTS_HXX_
#define KFB_OCP_BOUND_CONSTRAINTS_HXX_

#include <string>

#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {
namespace internal {

template <typename Bound>
std::vector<int> boundEntries(const std::vector<Bound>& bounds) {
  std::vector<int> entries;
  entries.reserve(bounds.size());
  for (const Bound& b : bounds) entries.push_back(b.entry);
  return entries;
}

}  // namespace internal

template <typename Scalar>
BoundConstraintsTpl<Scalar>::BoundConstraintsTpl(int state_dim, const std::vector<Bound>& bounds)
    : Base("BoundConstraints", state_dim, 1, internal::boundEntries(bounds)), bounds_(bounds) {
  for (std::size_t i = 0; i < bounds_.size(); ++i)
    requireFinite("BoundConstraints: bound " + std::to_string(i) + " value", bounds_[i].value);
}

template <typename Scalar>
Scalar BoundConstraintsTpl<Scalar>::evaluate(const Eigen::Ref<const VectorXs>& x,
                                             int i,
                                             LocalVector* gradient,
                                             LocalMatrix* hessian) const {
  const Bound& b = bounds_[std::size_t(i)];
  const Scalar sign = b.upper ? Scalar(1) : Scalar(-1);
  if (gradient) *gradient = LocalVector::Constant(1, sign);
  if (hessian) *hessian = LocalMatrix::Zero(1, 1);
  return sign * (x(b.entry) - b.value);
}

template <typename Scalar>
std::string BoundConstraintsTpl<Scalar>::violation(const Eigen::Ref<const VectorXs>& x,
                                                   int i,
                                                   Scalar) const {
  const Bound& b = bounds_[std::size_t(i)];
  return ": state entry " + std::to_string(b.entry) + " = " + internal::formatValue(x(b.entry)) +
         " violates its " + (b.upper ? "upper" : "lower") + " bound " +
         internal::formatValue(b.value) + " (constraint " + std::to_string(i) + ")";
}

}  // namespace kfb
/// \endcond

#endif  // KFB_OCP_BOUND_CONSTRAINTS_HXX_
