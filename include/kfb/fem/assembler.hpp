// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEM_ASSEMBLER_HPP_
#define KFB_FEM_ASSEMBLER_HPP_

#include <Eigen/SparseCore>

#include "kfb/fem/fwd.hpp"
#include "kfb/fem/q1-element.hpp"
#include "kfb/fem/structured-mesh.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief Global sparse assembly of Q1 stiffness and consistent mass on a structured mesh.
///
/// Global dofs are (u_x, u_y) per node in node-id order: node n owns dofs 2n and 2n+1.
template <typename Scalar_>
class FemAssemblerTpl {
 public:
  using Scalar = Scalar_;
  using SparseMatrixXs = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;
  using Mesh = StructuredMeshTpl<Scalar>;
  using Element = Q1ElementTpl<Scalar>;

  /// \brief Global stiffness K (2·numNodes square, symmetric positive semidefinite).
  static SparseMatrixXs stiffness(const Mesh& mesh, const Element& element);
  /// \brief Global consistent mass M (2·numNodes square, symmetric positive definite).
  static SparseMatrixXs mass(const Mesh& mesh, const Element& element);

 private:
  template <typename ElementMatrix>
  static SparseMatrixXs assemble(const Mesh& mesh, ElementMatrix&& element_matrix);
};

}  // namespace kfb

#include "kfb/fem/assembler.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::FemAssemblerTpl)

#endif  // KFB_FEM_ASSEMBLER_HPP_
