// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_REDUCED_GST_OCP_HXX_
#define KFB_OCP_REDUCED_GST_OCP_HXX_

#include <string>
#include <vector>

#include "kfb/errors.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/ocp/reduced-ball-obstacle.hpp"

/// \cond INTERNAL
namespace kfb {

namespace internal {

// The reductions' interface: the gripper's two dofs, kept exactly.
template <typename Scalar>
std::vector<int> gstInterfaceDofs(const GstModelTpl<Scalar>& model) {
  const int gripper = model.coupling().gripperDof();
  return {gripper, gripper + 1};
}

}  // namespace internal

template <typename Scalar>
CraigBamptonReductionTpl<Scalar> reduceGstModel(const GstModelTpl<Scalar>& model, int modes) {
  return CraigBamptonReductionTpl<Scalar>(model.massGS(), model.stiffnessGS(),
                                          internal::gstInterfaceDofs(model), modes);
}

template <typename Scalar>
CraigBamptonReductionTpl<Scalar> reduceGstModelToNeglectedEffectiveMass(
    const GstModelTpl<Scalar>& model, Scalar tolerance) {
  return CraigBamptonReductionTpl<Scalar>::withNeglectedEffectiveMass(
      model.massGS(), model.stiffnessGS(), internal::gstInterfaceDofs(model), tolerance);
}

template <typename Scalar>
DescriptorOcpTpl<Scalar> makeReducedGstOcp(const GstModelTpl<Scalar>& model,
                                           const CraigBamptonReductionTpl<Scalar>& reduction) {
  using MatrixXs = typename DescriptorOcpTpl<Scalar>::MatrixXs;
  using SparseMatrixXs = typename DescriptorOcpTpl<Scalar>::SparseMatrixXs;
  const Eigen::Index nq = model.numReducedDofs(), r = reduction.reducedDim();
  if (reduction.fullDim() != nq)
    throw InvalidArgument("reduced GST problem: the reduction is of " +
                          std::to_string(reduction.fullDim()) + " dofs, the model has " +
                          std::to_string(nq));
  const auto& p = model.parameters();
  const MatrixXs& t = reduction.basis();
  const MatrixXs eye = MatrixXs::Identity(r, r);
  MatrixXs e = MatrixXs::Zero(2 * r, 2 * r), a = MatrixXs::Zero(2 * r, 2 * r);
  e.topLeftCorner(r, r) = eye;
  e.bottomRightCorner(r, r) = reduction.reduce(model.massGS());
  a.topRightCorner(r, r) = eye;
  a.bottomLeftCorner(r, r) = -reduction.reduce(model.stiffnessGS());
  a.bottomRightCorner(r, r) = -reduction.reduce(model.dampingGS());
  const MatrixXs d = MatrixXs(model.D()).bottomRows(nq);  // D = [0; B]
  MatrixXs dr = MatrixXs::Zero(2 * r, d.cols());
  dr.bottomRows(r) = t.transpose() * d;
  // Q = diag(q_pos I, q_vel I) on [q; q̇] (makeGstOcp).
  MatrixXs q = MatrixXs::Zero(2 * r, 2 * r);
  const MatrixXs gram = t.transpose() * t;
  q.topLeftCorner(r, r) = p.cost.q_pos * gram;
  q.bottomRightCorner(r, r) = p.cost.q_vel * gram;
  const MatrixXs ru = p.cost.r_u * MatrixXs::Identity(model.controlDim(), model.controlDim());
  const auto sparse = [](const MatrixXs& m) { return SparseMatrixXs(m.sparseView()); };
  return DescriptorOcpTpl<Scalar>(
      sparse(e), sparse(a), sparse(dr), sparse(q), ru, p.horizon,
      ExponentialPenaltyTpl<Scalar>(
          ReducedBallObstacleTpl<Scalar>(makeGstObstacle(model), t, static_cast<int>(2 * r)),
          p.obstacle.beta));
}

}  // namespace kfb
/// \endcond

#endif  // KFB_OCP_REDUCED_GST_OCP_HXX_
