// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_BVP_BOUNDARY_CONDITIONS_HPP_
#define KFB_BVP_BOUNDARY_CONDITIONS_HPP_

#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "kfb/bvp/fwd.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief Linear separated boundary conditions of a two-point BVP on [0, T]:
/// \f[ B_a z(0) = g_a \;(n_a \text{ rows}), \qquad B_b z(T) = g_b \;(n_b \text{ rows}),
///     \qquad n_a + n_b = n. \f]
/// Separated conditions give the collocation system its almost-block-diagonal shape.
template <typename Scalar_>
struct SeparatedBoundaryConditionsTpl {
  using Scalar = Scalar_;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using SparseMatrixXs = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;

  SparseMatrixXs left;   ///< B_a (n_a × n)
  VectorXs left_value;   ///< g_a (size n_a)
  SparseMatrixXs right;  ///< B_b (n_b × n)
  VectorXs right_value;  ///< g_b (size n_b)

  /// \brief Component-fixing conditions z_k(0) = a_k for k ∈ left_components and
  /// z_k(T) = b_k for k ∈ right_components.
  static SeparatedBoundaryConditionsTpl fixComponents(int n,
                                                      const std::vector<int>& left_components,
                                                      const VectorXs& left_values,
                                                      const std::vector<int>& right_components,
                                                      const VectorXs& right_values);

  /// \brief Checks sizes against the state dimension n and finiteness.
  /// \throws InvalidArgument
  void validate(int n) const;
};

}  // namespace kfb

#include "kfb/bvp/boundary-conditions.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_STRUCT(kfb::SeparatedBoundaryConditionsTpl)

#endif  // KFB_BVP_BOUNDARY_CONDITIONS_HPP_
