// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEM_GRIPPER_COUPLING_HPP_
#define KFB_FEM_GRIPPER_COUPLING_HPP_

#include <vector>

#include <Eigen/SparseCore>

#include "kfb/fem/fwd.hpp"
#include "kfb/fem/structured-mesh.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief Rigid coupling of the top edge Γ_N to a translational gripper, by elimination.
///
/// Reduced coordinates q = [q_e; q_s] (docs/benchmark.md §2): q_e holds (u_x, u_y) of every node
/// not on Γ_N in increasing node id, q_s ∈ R² the gripper displacement; n_q = 2·n_free + 2. The
/// matrix T (2·numNodes × n_q) maps q to all nodal displacements: free dofs are copied, clamped
/// nodes take q_s. Reduced operators are Tᵀ K T; the gripper's own mass is added by the model.
template <typename Scalar_>
class GripperCouplingTpl {
 public:
  using Scalar = Scalar_;
  using SparseMatrixXs = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;
  using Mesh = StructuredMeshTpl<Scalar>;

  explicit GripperCouplingTpl(const Mesh& mesh);

  /// Node ids not on Γ_N, increasing; free node k owns q entries 2k and 2k+1.
  const std::vector<int>& freeNodes() const { return free_nodes_; }
  /// Node ids on Γ_N, increasing.
  const std::vector<int>& clampedNodes() const { return clamped_nodes_; }
  int numFreeNodes() const { return static_cast<int>(free_nodes_.size()); }
  /// n_q = 2·n_free + 2.
  int numReducedDofs() const { return 2 * numFreeNodes() + 2; }
  /// Index in q of the gripper's x displacement (its y displacement follows).
  int gripperDof() const { return 2 * numFreeNodes(); }
  /// The elimination matrix T (2·numNodes × n_q).
  const SparseMatrixXs& transformation() const { return t_; }
  /// \brief Tᵀ X T for a full-mesh operator X (2·numNodes square).
  SparseMatrixXs reduce(const SparseMatrixXs& full) const;

 private:
  std::vector<int> free_nodes_, clamped_nodes_;
  SparseMatrixXs t_;
};

}  // namespace kfb

#include "kfb/fem/gripper-coupling.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::GripperCouplingTpl)

#endif  // KFB_FEM_GRIPPER_COUPLING_HPP_
