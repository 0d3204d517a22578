// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEM_STRUCTURED_MESH_HXX_
#define KFB_FEM_STRUCTURED_MESH_HXX_

#include <string>

#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
StructuredMeshTpl<Scalar>::StructuredMeshTpl(Scalar lx, Scalar ly, int nx, int ny)
    : lx_(lx), ly_(ly), nx_(nx), ny_(ny) {
  requirePositive("mesh.Lx", lx);
  requirePositive("mesh.Ly", ly);
  if (nx < 1) internal::throwOutOfRange("mesh.nx", nx, "an integer >= 1");
  if (ny < 1) internal::throwOutOfRange("mesh.ny", ny, "an integer >= 1");
  // Checked in 64 bit: (nx+1)(ny+1) could overflow int before the comparison.
  if (static_cast<long long>(nx + 1LL) * (ny + 1LL) > kMaxNodes)
    throw InvalidArgument("mesh.nx × mesh.ny = " + std::to_string(nx) + " × " + std::to_string(ny) +
                          " is too fine: expected at most " + std::to_string(kMaxNodes) + " nodes");
}

template <typename Scalar>
typename StructuredMeshTpl<Scalar>::Vector2s StructuredMeshTpl<Scalar>::nodePosition(int id) const {
  const int i = id % (nx_ + 1);
  const int j = id / (nx_ + 1);
  return Vector2s(Scalar(i) * lx_ / Scalar(nx_), Scalar(j) * ly_ / Scalar(ny_));
}

template <typename Scalar>
typename StructuredMeshTpl<Scalar>::Matrix2Xs StructuredMeshTpl<Scalar>::nodePositions() const {
  Matrix2Xs positions(2, numNodes());
  for (int id = 0; id < numNodes(); ++id) positions.col(id) = nodePosition(id);
  return positions;
}

template <typename Scalar>
std::array<int, 4> StructuredMeshTpl<Scalar>::elementNodes(int e) const {
  const int i = e % nx_;
  const int j = e / nx_;
  return {nodeId(i, j), nodeId(i + 1, j), nodeId(i + 1, j + 1), nodeId(i, j + 1)};
}

template <typename Scalar>
typename StructuredMeshTpl<Scalar>::Corners StructuredMeshTpl<Scalar>::elementCorners(int e) const {
  Corners corners;
  const auto nodes = elementNodes(e);
  for (int a = 0; a < 4; ++a) corners.col(a) = nodePosition(nodes[a]);
  return corners;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_FEM_STRUCTURED_MESH_HXX_
