// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_TEST_FULL_JACOBIAN_ONLY_HPP_
#define KFB_TEST_FULL_JACOBIAN_ONLY_HPP_

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace kfb_test {

/// A BVP problem seen through the basic Problem concept only (no split Jacobian), so that
/// CollocationSolver takes its generic path: the second method against which the split-Jacobian
/// path is compared.
template <typename P>
struct FullJacobianOnly {
  using Scalar = typename P::Scalar;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using SparseMatrixXs = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;
  const P& p;
  int dim() const { return p.dim(); }
  const SparseMatrixXs& massMatrix() const { return p.massMatrix(); }
  void rhs(Scalar t, const Eigen::Ref<const VectorXs>& z, Eigen::Ref<VectorXs> g) const {
    p.rhs(t, z, g);
  }
  void jacobian(Scalar t, const Eigen::Ref<const VectorXs>& z, SparseMatrixXs& j) const {
    p.jacobian(t, z, j);
  }
};

}  // namespace kfb_test

#endif  // KFB_TEST_FULL_JACOBIAN_ONLY_HPP_
