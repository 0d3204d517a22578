// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_GST_OCP_HXX_
#define KFB_OCP_GST_OCP_HXX_

/// \cond INTERNAL
namespace kfb {
namespace internal {

template <typename Scalar>
BallObstacleTpl<Scalar> gstBall(const GstModelTpl<Scalar>& model,
                                const WatchedPointsTpl<Scalar>& points) {
  const auto& obstacle = model.parameters().obstacle;
  return BallObstacleTpl<Scalar>(obstacle.center, obstacle.radius, points.reference_positions,
                                 points.dofs, model.stateDim());
}

}  // namespace internal

template <typename Scalar>
BallObstacleTpl<Scalar> makeGstObstacle(const GstModelTpl<Scalar>& model) {
  return internal::gstBall(model, model.obstacleNodes());
}

template <typename Scalar>
BallObstacleTpl<Scalar> makeGstBodyObstacle(const GstModelTpl<Scalar>& model) {
  return internal::gstBall(model, model.bodyNodes());
}

template <typename Scalar>
DescriptorOcpTpl<Scalar> makeGstOcp(const GstModelTpl<Scalar>& model) {
  using SparseMatrixXs = typename DescriptorOcpTpl<Scalar>::SparseMatrixXs;
  using MatrixXs = typename DescriptorOcpTpl<Scalar>::MatrixXs;
  const auto& p = model.parameters();
  const int n = model.stateDim(), nq = model.numReducedDofs();
  SparseMatrixXs q(n, n);
  q.reserve(Eigen::VectorXi::Constant(n, 1));
  for (int i = 0; i < n; ++i) q.insert(i, i) = i < nq ? p.cost.q_pos : p.cost.q_vel;
  const MatrixXs r = p.cost.r_u * MatrixXs::Identity(model.controlDim(), model.controlDim());
  return DescriptorOcpTpl<Scalar>(
      model.E(), model.A(), model.D(), std::move(q), r, p.horizon,
      ExponentialPenaltyTpl<Scalar>(makeGstObstacle(model), p.obstacle.beta));
}

}  // namespace kfb
/// \endcond

#endif  // KFB_OCP_GST_OCP_HXX_
