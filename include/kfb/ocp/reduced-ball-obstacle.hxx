// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_REDUCED_BALL_OBSTACLE_HXX_
#define KFB_OCP_REDUCED_BALL_OBSTACLE_HXX_

#include <string>
#include <vector>

#include "kfb/errors.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {
namespace internal {

/// Every constraint reads the same local state: the k reduced positions 0, …, k − 1.
inline std::vector<int> sharedLocalDofs(int constraints, int k) {
  std::vector<int> dofs(std::size_t(constraints) * std::size_t(k));
  for (std::size_t i = 0; i < dofs.size(); ++i) dofs[i] = static_cast<int>(i % std::size_t(k));
  return dofs;
}

}  // namespace internal

template <typename Scalar>
ReducedBallObstacleTpl<Scalar>::ReducedBallObstacleTpl(const BallObstacleTpl<Scalar>& full,
                                                       const MatrixXs& basis,
                                                       int state_dim)
    : Base("ReducedBallObstacle",
           state_dim,
           static_cast<int>(basis.cols()),
           internal::sharedLocalDofs(full.numConstraints(), static_cast<int>(basis.cols()))),
      center_(full.center()),
      radius_(full.radius()),
      reference_(full.referencePositions()),
      point_basis_(2 * full.numConstraints(), basis.cols()) {
  requireAllFinite("ReducedBallObstacle: basis", basis);
  for (int i = 0; i < full.numConstraints(); ++i) {
    const int dof = full.positionDof(i);
    if (dof + 1 >= basis.rows())
      throw InvalidArgument(
          "ReducedBallObstacle: watched point " + std::to_string(i) + " has position dofs " +
          std::to_string(dof) + ", " + std::to_string(dof + 1) + " but the basis has " +
          std::to_string(basis.rows()) + " rows; expected a basis of the full model's positions");
    point_basis_.template middleRows<2>(2 * i) = basis.template middleRows<2>(dof);
  }
}

template <typename Scalar>
typename ReducedBallObstacleTpl<Scalar>::Vector2s ReducedBallObstacleTpl<Scalar>::position(
    const Eigen::Ref<const VectorXs>& x, int i) const {
  const Eigen::Index k = point_basis_.cols();
  return reference_.col(i) + point_basis_.template middleRows<2>(2 * i) * x.head(k);
}

template <typename Scalar>
Scalar ReducedBallObstacleTpl<Scalar>::evaluate(const Eigen::Ref<const VectorXs>& x,
                                                int i,
                                                LocalVector* gradient,
                                                LocalMatrix* hessian) const {
  const auto phi = point_basis_.template middleRows<2>(2 * i);
  const Vector2s w = center_ - position(x, i);
  if (gradient) gradient->noalias() = Scalar(2) * phi.transpose() * w;
  if (hessian) hessian->noalias() = Scalar(-2) * phi.transpose() * phi;
  return radius_ * radius_ - w.squaredNorm();
}

template <typename Scalar>
void ReducedBallObstacleTpl<Scalar>::requirePenaltySharpness(Scalar beta) const {
  internal::requireBallPenaltySharpness(beta, radius_);
}

template <typename Scalar>
std::string ReducedBallObstacleTpl<Scalar>::violation(const Eigen::Ref<const VectorXs>& x,
                                                      int i,
                                                      Scalar c) const {
  return internal::ballViolation<Scalar>(i, position(x, i), c);
}

}  // namespace kfb
/// \endcond

#endif  // KFB_OCP_REDUCED_BALL_OBSTACLE_HXX_
