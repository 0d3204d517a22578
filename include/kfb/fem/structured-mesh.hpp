// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEM_STRUCTURED_MESH_HPP_
#define KFB_FEM_STRUCTURED_MESH_HPP_

#include <array>

#include <Eigen/Core>

#include "kfb/fem/fwd.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief Structured mesh of nx × ny bilinear quadrilaterals on [0, Lx] × [0, Ly].
///
/// Node (i, j), i = 0..nx, j = 0..ny, sits at X = (i·Lx/nx, j·Ly/ny) and has id i + j·(nx+1)
/// (docs/benchmark.md §1). Elements are numbered the same way, e = i + j·nx, and list their corners
/// counter-clockwise from the lower-left one.
/// \tparam Scalar_ floating-point type.
template <typename Scalar_>
class StructuredMeshTpl {
 public:
  using Scalar = Scalar_;
  using Vector2s = Eigen::Matrix<Scalar, 2, 1>;
  using Matrix2Xs = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>;
  using Corners = Eigen::Matrix<Scalar, 2, 4>;

  /// \param[in] lx domain width (> 0)  \param[in] ly domain height (> 0)
  /// \param[in] nx elements along x (>= 1)  \param[in] ny elements along y (>= 1)
  /// \throws InvalidArgument naming `mesh.Lx`, `mesh.Ly`, `mesh.nx` or `mesh.ny`.
  StructuredMeshTpl(Scalar lx, Scalar ly, int nx, int ny);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  Scalar lx() const { return lx_; }
  Scalar ly() const { return ly_; }
  int numNodes() const { return (nx_ + 1) * (ny_ + 1); }
  int numElements() const { return nx_ * ny_; }

  /// \brief Id of node (i, j).
  int nodeId(int i, int j) const { return i + j * (nx_ + 1); }
  /// \brief Reference position of a node.
  Vector2s nodePosition(int id) const;
  /// \brief Reference positions of all nodes (2 × numNodes), column = node id.
  Matrix2Xs nodePositions() const;
  /// \brief Node ids of element e, counter-clockwise from the lower-left corner.
  std::array<int, 4> elementNodes(int e) const;
  /// \brief Corner positions of element e (2 × 4), in the order of elementNodes().
  Corners elementCorners(int e) const;
  /// \brief Whether the node lies on the top edge y = Ly (the coupling boundary Γ_N).
  bool isOnTopEdge(int id) const { return id / (nx_ + 1) == ny_; }

  /// Upper bound on the node count, so that dof indices fit comfortably in `int`.
  static constexpr int kMaxNodes = 10'000'000;

 private:
  Scalar lx_, ly_;
  int nx_, ny_;
};

}  // namespace kfb

#include "kfb/fem/structured-mesh.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::StructuredMeshTpl)

#endif  // KFB_FEM_STRUCTURED_MESH_HPP_
