// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEM_GST_MODEL_HXX_
#define KFB_FEM_GST_MODEL_HXX_

#include <vector>

#include "kfb/fem/assembler.hpp"
#include "kfb/memory-limit.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {
namespace internal {

// Appends the entries of `block`, shifted by (row0, col0) and scaled, to a triplet list.
template <typename Scalar, typename Sparse>
void appendBlock(std::vector<Eigen::Triplet<Scalar, int>>& triplets,
                 const Sparse& block,
                 int row0,
                 int col0,
                 Scalar scale) {
  for (int k = 0; k < block.outerSize(); ++k)
    for (typename Sparse::InnerIterator it(block, k); it; ++it)
      triplets.emplace_back(row0 + it.row(), col0 + it.col(), scale * it.value());
}

template <typename Scalar>
Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int> sparseIdentity(int n) {
  Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int> eye(n, n);
  eye.setIdentity();
  return eye;
}

}  // namespace internal

template <typename Scalar>
long GstModelTpl<Scalar>::stateDim(const Parameters& parameters) {
  parameters.validate();
  const long free_nodes = long(parameters.mesh.nx + 1) * long(parameters.mesh.ny);
  return 2 * (2 * free_nodes + 2);
}

template <typename Scalar>
double GstModelTpl<Scalar>::assemblyMemoryEstimate(const Parameters& parameters) {
  parameters.validate();
  return 5.0e3 * (sizeof(Scalar) / 8.0) * double(parameters.mesh.nx) * double(parameters.mesh.ny);
}

template <typename Scalar>
GstModelTpl<Scalar>::GstModelTpl(const Parameters& parameters)
    : parameters_((
          parameters.validate(),
          requireMemory("the assembly of the GST model on a " + std::to_string(parameters.mesh.nx) +
                            " x " + std::to_string(parameters.mesh.ny) +
                            " mesh (N = " + std::to_string(stateDim(parameters)) + ")",
                        assemblyMemoryEstimate(parameters)),
          parameters)),
      mesh_(parameters.mesh.Lx, parameters.mesh.Ly, parameters.mesh.nx, parameters.mesh.ny),
      coupling_(mesh_) {
  const Q1ElementTpl<Scalar> element(parameters_.planeStressMaterial());
  k_full_ = FemAssemblerTpl<Scalar>::stiffness(mesh_, element);
  m_full_ = FemAssemblerTpl<Scalar>::mass(mesh_, element);

  const int nq = coupling_.numReducedDofs();
  const int gripper = coupling_.gripperDof();
  k_gs_ = coupling_.reduce(k_full_);
  SparseMatrixXs gripper_mass(nq, nq);
  gripper_mass.insert(gripper, gripper) = parameters_.gripper.mass;
  gripper_mass.insert(gripper + 1, gripper + 1) = parameters_.gripper.mass;
  m_gs_ = coupling_.reduce(m_full_) + gripper_mass;
  c_gs_ = parameters_.damping.alpha * m_gs_ + parameters_.damping.beta * k_gs_;

  // First-order form, x = [q; q̇].
  const int n = 2 * nq;
  const SparseMatrixXs eye = internal::sparseIdentity<Scalar>(nq);
  std::vector<Eigen::Triplet<Scalar, int>> triplets;
  internal::appendBlock(triplets, eye, 0, 0, Scalar(1));
  internal::appendBlock(triplets, m_gs_, nq, nq, Scalar(1));
  e_.resize(n, n);
  e_.setFromTriplets(triplets.begin(), triplets.end());

  triplets.clear();
  internal::appendBlock(triplets, eye, 0, nq, Scalar(1));
  internal::appendBlock(triplets, k_gs_, nq, 0, Scalar(-1));
  internal::appendBlock(triplets, c_gs_, nq, nq, Scalar(-1));
  a_.resize(n, n);
  a_.setFromTriplets(triplets.begin(), triplets.end());

  d_.resize(n, 2);
  d_.insert(nq + gripper, 0) = Scalar(1);
  d_.insert(nq + gripper + 1, 1) = Scalar(1);
}

template <typename Scalar>
Scalar GstModelTpl<Scalar>::totalMass() const {
  VectorXs rx = VectorXs::Zero(numReducedDofs());
  for (int k = 0; k < numReducedDofs(); k += 2) rx(k) = Scalar(1);
  return rx.dot(m_gs_ * rx);
}

template <typename Scalar>
typename GstModelTpl<Scalar>::VectorXs GstModelTpl<Scalar>::startState(Scalar dx,
                                                                       Scalar dy,
                                                                       Scalar vx,
                                                                       Scalar vy) const {
  requireFinite("start state dx", dx);
  requireFinite("start state dy", dy);
  requireFinite("start state vx", vx);
  requireFinite("start state vy", vy);
  const int nq = numReducedDofs();
  VectorXs x(stateDim());
  for (int k = 0; k < nq; k += 2) {
    x(k) = dx;
    x(k + 1) = dy;
    x(nq + k) = vx;
    x(nq + k + 1) = vy;
  }
  return x;
}

template <typename Scalar>
typename GstModelTpl<Scalar>::WatchedPoints GstModelTpl<Scalar>::watchedNodes(
    bool with_clamped) const {
  const auto& free = coupling_.freeNodes();
  const auto& clamped = coupling_.clampedNodes();
  const int count = static_cast<int>(free.size() + (with_clamped ? clamped.size() : 0));
  WatchedPoints points{Matrix2Xs(2, count), {}};
  points.dofs.reserve(count);
  int column = 0;
  for (int k = 0; k < coupling_.numFreeNodes(); ++k) {
    points.reference_positions.col(column++) = mesh_.nodePosition(free[k]);
    points.dofs.push_back(2 * k);
  }
  if (with_clamped)
    for (const int id : clamped) {
      points.reference_positions.col(column++) = mesh_.nodePosition(id);
      points.dofs.push_back(coupling_.gripperDof());
    }
  return points;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_FEM_GST_MODEL_HXX_
