// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEM_ASSEMBLER_HXX_
#define KFB_FEM_ASSEMBLER_HXX_

#include <algorithm>
#include <cmath>
#include <vector>

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
template <typename ElementMatrix>
typename FemAssemblerTpl<Scalar>::SparseMatrixXs FemAssemblerTpl<Scalar>::assemble(
    const Mesh& mesh, ElementMatrix&& element_matrix) {
  const int ndof = 2 * mesh.numNodes();
  std::vector<Eigen::Triplet<Scalar, int>> triplets;
  triplets.reserve(static_cast<std::size_t>(mesh.numElements()) * 64);
  for (int e = 0; e < mesh.numElements(); ++e) {
    const auto nodes = mesh.elementNodes(e);
    const Eigen::Matrix<Scalar, 8, 8> ke = element_matrix(mesh.elementCorners(e));
    for (int a = 0; a < 4; ++a)
      for (int ca = 0; ca < 2; ++ca)
        for (int b = 0; b < 4; ++b)
          for (int cb = 0; cb < 2; ++cb)
            triplets.emplace_back(2 * nodes[a] + ca, 2 * nodes[b] + cb, ke(2 * a + ca, 2 * b + cb));
  }
  SparseMatrixXs global(ndof, ndof);
  global.setFromTriplets(triplets.begin(), triplets.end());  // sums duplicates
  // Couplings that cancel analytically between neighbouring elements sum to round-off
  // (~1e-17 relative) whose value, and so whether it is exactly 0, depends on the CPU's use of
  // FMA. Dropping them makes the sparsity pattern — and every matrix built from it — the same
  // on every machine; no genuine entry is within 10 orders of magnitude of this threshold.
  using std::abs;
  Scalar largest(0);
  for (Eigen::Index k = 0; k < global.outerSize(); ++k)
    for (typename SparseMatrixXs::InnerIterator it(global, k); it; ++it)
      largest = std::max(largest, Scalar(abs(it.value())));
  global.prune(largest, Scalar(1e-13));
  return global;
}

template <typename Scalar>
typename FemAssemblerTpl<Scalar>::SparseMatrixXs FemAssemblerTpl<Scalar>::stiffness(
    const Mesh& mesh, const Element& element) {
  return assemble(mesh, [&](const auto& corners) { return element.stiffness(corners); });
}

template <typename Scalar>
typename FemAssemblerTpl<Scalar>::SparseMatrixXs FemAssemblerTpl<Scalar>::mass(
    const Mesh& mesh, const Element& element) {
  return assemble(mesh, [&](const auto& corners) { return element.mass(corners); });
}

}  // namespace kfb
/// \endcond

#endif  // KFB_FEM_ASSEMBLER_HXX_
