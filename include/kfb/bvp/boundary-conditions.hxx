// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_BVP_BOUNDARY_CONDITIONS_HXX_
#define KFB_BVP_BOUNDARY_CONDITIONS_HXX_

#include <string>

#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
SeparatedBoundaryConditionsTpl<Scalar> SeparatedBoundaryConditionsTpl<Scalar>::fixComponents(
    int n,
    const std::vector<int>& left_components,
    const VectorXs& left_values,
    const std::vector<int>& right_components,
    const VectorXs& right_values) {
  auto selector = [n](const std::vector<int>& components, const char* side) {
    SparseMatrixXs s(static_cast<int>(components.size()), n);
    for (int r = 0; r < static_cast<int>(components.size()); ++r) {
      if (components[r] < 0 || components[r] >= n)
        internal::throwOutOfRange(std::string("boundary condition: ") + side + " component",
                                  components[r], "0 <= k < n = " + std::to_string(n));
      s.insert(r, components[r]) = Scalar(1);
    }
    s.makeCompressed();
    return s;
  };
  SeparatedBoundaryConditionsTpl bc;
  bc.left = selector(left_components, "left");
  bc.left_value = left_values;
  bc.right = selector(right_components, "right");
  bc.right_value = right_values;
  return bc;
}

template <typename Scalar>
void SeparatedBoundaryConditionsTpl<Scalar>::validate(int n) const {
  if (left.cols() != n || right.cols() != n)
    throw InvalidArgument("boundary conditions: B_a and B_b must have n = " + std::to_string(n) +
                          " columns");
  if (left.rows() + right.rows() != n)
    throw InvalidArgument(
        "boundary conditions: n_a + n_b = " + std::to_string(left.rows() + right.rows()) +
        ", expected n = " + std::to_string(n));
  requireSize("boundary conditions: g_a", left_value, left.rows());
  requireSize("boundary conditions: g_b", right_value, right.rows());
  requireAllFinite("boundary conditions: g_a", left_value);
  requireAllFinite("boundary conditions: g_b", right_value);
}

}  // namespace kfb
/// \endcond

#endif  // KFB_BVP_BOUNDARY_CONDITIONS_HXX_
