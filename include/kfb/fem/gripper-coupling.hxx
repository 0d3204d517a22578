// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEM_GRIPPER_COUPLING_HXX_
#define KFB_FEM_GRIPPER_COUPLING_HXX_

#include <string>

#include "kfb/errors.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
GripperCouplingTpl<Scalar>::GripperCouplingTpl(const Mesh& mesh) {
  for (int id = 0; id < mesh.numNodes(); ++id)
    (mesh.isOnTopEdge(id) ? clamped_nodes_ : free_nodes_).push_back(id);
  std::vector<Eigen::Triplet<Scalar, int>> triplets;
  triplets.reserve(2 * static_cast<std::size_t>(mesh.numNodes()));
  for (int k = 0; k < numFreeNodes(); ++k)
    for (int c = 0; c < 2; ++c) triplets.emplace_back(2 * free_nodes_[k] + c, 2 * k + c, Scalar(1));
  for (const int id : clamped_nodes_)
    for (int c = 0; c < 2; ++c) triplets.emplace_back(2 * id + c, gripperDof() + c, Scalar(1));
  t_.resize(2 * mesh.numNodes(), numReducedDofs());
  t_.setFromTriplets(triplets.begin(), triplets.end());
}

template <typename Scalar>
typename GripperCouplingTpl<Scalar>::SparseMatrixXs GripperCouplingTpl<Scalar>::reduce(
    const SparseMatrixXs& full) const {
  if (full.rows() != t_.rows() || full.cols() != t_.rows())
    throw InvalidArgument("GripperCoupling::reduce: operator is " + std::to_string(full.rows()) +
                          " × " + std::to_string(full.cols()) + ", expected " +
                          std::to_string(t_.rows()) + " square");
  SparseMatrixXs reduced = SparseMatrixXs(t_.transpose()) * full * t_;
  reduced.prune(Scalar(0));
  return reduced;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_FEM_GRIPPER_COUPLING_HXX_
