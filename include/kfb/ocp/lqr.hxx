// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_LQR_HXX_
#define KFB_OCP_LQR_HXX_

#include <string>

#include "kfb/errors.hpp"
#include "kfb/memory-limit.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
LqrTpl<Scalar>::LqrTpl(const SparseMatrixXs& e,
                       const SparseMatrixXs& a,
                       const SparseMatrixXs& d,
                       const SparseMatrixXs& q,
                       const MatrixXs& r,
                       const CareOptions& options)
    : LqrTpl(DescriptorLuTpl<Scalar>(e, "LQR"), a, d, q, r, options) {}

template <typename Scalar>
LqrTpl<Scalar>::LqrTpl(const DescriptorOcpTpl<Scalar>& ocp, const CareOptions& options)
    : LqrTpl(ocp.eLu(), ocp.A(), ocp.D(), ocp.Q(), ocp.R(), options) {}

template <typename Scalar>
LqrTpl<Scalar>::LqrTpl(const DescriptorLuTpl<Scalar>& e_lu,
                       const SparseMatrixXs& a,
                       const SparseMatrixXs& d,
                       const SparseMatrixXs& q,
                       const MatrixXs& r,
                       const CareOptions& options) {
  const Eigen::Index n = e_lu.size();
  if (a.rows() != n || a.cols() != n || d.rows() != n)
    throw InvalidArgument(
        "LQR: E and A must be N × N and D must have N rows (N = " + std::to_string(n) + ")");
  requireMemory("the LQR (dense Riccati solve) for N = " + std::to_string(n) + " states",
                memoryEstimate(n));
  a_tilde_ = e_lu.solve(MatrixXs(a));
  b_tilde_ = e_lu.solve(MatrixXs(d));
  solution_ = CareSolverTpl<Scalar>::solve(a_tilde_, b_tilde_, MatrixXs(q), r, options);
  gain_ = r.llt().solve(b_tilde_.transpose() * solution_.P);
}

template <typename Scalar>
LqrTpl<Scalar>::LqrTpl(const GstModelTpl<Scalar>& model, const CareOptions& options)
    : LqrTpl(makeGstOcp(model), options) {}

template <typename Scalar>
Scalar LqrTpl<Scalar>::value(const Eigen::Ref<const VectorXs>& x) const {
  requireSize("LQR: state x", x, stateDim());
  return x.dot(solution_.P * x);
}

template <typename Scalar>
typename LqrTpl<Scalar>::VectorXs LqrTpl<Scalar>::valueGradient(
    const Eigen::Ref<const VectorXs>& x) const {
  requireSize("LQR: state x", x, stateDim());
  return Scalar(2) * (solution_.P * x);
}

template <typename Scalar>
typename LqrTpl<Scalar>::VectorXs LqrTpl<Scalar>::control(
    const Eigen::Ref<const VectorXs>& x) const {
  requireSize("LQR: state x", x, stateDim());
  return -(gain_ * x);
}

}  // namespace kfb
/// \endcond

#endif  // KFB_OCP_LQR_HXX_
