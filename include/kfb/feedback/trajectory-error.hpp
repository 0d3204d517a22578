// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEEDBACK_TRAJECTORY_ERROR_HPP_
#define KFB_FEEDBACK_TRAJECTORY_ERROR_HPP_

#include <cmath>
#include <string>

#include <Eigen/Core>

#include "kfb/errors.hpp"
#include "kfb/validation.hpp"

namespace kfb {

/// \brief The spec's L2-error (section 6) of a trajectory against a reference on the same grid:
/// sqrt(Σᵢ ‖x_ref,i − xᵢ‖² / Σᵢ ‖x_ref,i‖²), columns are times.
/// \throws InvalidArgument for different sizes, non-finite entries or a zero reference.
template <typename DerivedRef, typename Derived>
typename Derived::Scalar l2Error(const Eigen::MatrixBase<DerivedRef>& reference,
                                 const Eigen::MatrixBase<Derived>& x) {
  if (reference.rows() != x.rows() || reference.cols() != x.cols())
    throw InvalidArgument("L2 error: reference is " + std::to_string(reference.rows()) + " x " +
                          std::to_string(reference.cols()) + " but the trajectory " +
                          std::to_string(x.rows()) + " x " + std::to_string(x.cols()) +
                          " (same grid required)");
  requireAllFinite("L2 error: reference", reference);
  requireAllFinite("L2 error: trajectory", x);
  const auto norm2 = reference.squaredNorm();
  if (!(norm2 > 0)) throw InvalidArgument("L2 error: the reference trajectory is zero");
  using std::sqrt;
  return sqrt((reference - x).squaredNorm() / norm2);
}

}  // namespace kfb

#endif  // KFB_FEEDBACK_TRAJECTORY_ERROR_HPP_
