// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEM_BALL_OBSTACLE_HXX_
#define KFB_FEM_BALL_OBSTACLE_HXX_

#include <limits>
#include <string>

#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
BallObstacleTpl<Scalar>::BallObstacleTpl(const Vector2s& center,
                                         Scalar radius,
                                         const Matrix2Xs& reference_positions,
                                         std::vector<int> position_dofs,
                                         int state_dim)
    : center_(center),
      radius_(radius),
      reference_(reference_positions),
      dofs_(std::move(position_dofs)),
      state_dim_(state_dim) {
  requireAllFinite("obstacle.center", center_);
  requirePositive("obstacle.radius", radius_);
  requireAllFinite("BallObstacle: reference_positions", reference_);
  if (reference_.cols() != static_cast<Eigen::Index>(dofs_.size()))
    throw InvalidArgument("BallObstacle: " + std::to_string(reference_.cols()) +
                          " reference positions but " + std::to_string(dofs_.size()) +
                          " position dofs");
  for (const int dof : dofs_)
    if (dof < 0 || dof + 1 >= state_dim_)
      internal::throwOutOfRange("BallObstacle: position dof", dof,
                                "0 <= dof < state_dim - 1 = " + std::to_string(state_dim_ - 1));
}

template <typename Scalar>
void BallObstacleTpl<Scalar>::checkState(const Eigen::Ref<const VectorXs>& x) const {
  requireSize("BallObstacle: state x", x, state_dim_);
}

template <typename Scalar>
void BallObstacleTpl<Scalar>::constraints(const Eigen::Ref<const VectorXs>& x,
                                          Eigen::Ref<VectorXs> c) const {
  checkState(x);
  requireSize("BallObstacle: output c", c, numConstraints());
  for (int i = 0; i < numConstraints(); ++i) c(i) = radius_ * radius_ - offset(x, i).squaredNorm();
}

template <typename Scalar>
Scalar BallObstacleTpl<Scalar>::maxConstraint(const Eigen::Ref<const VectorXs>& x) const {
  checkState(x);
  Scalar worst = -std::numeric_limits<Scalar>::infinity();
  for (int i = 0; i < numConstraints(); ++i) {
    const Scalar c = radius_ * radius_ - offset(x, i).squaredNorm();
    if (c > worst) worst = c;
  }
  return worst;
}

template <typename Scalar>
void BallObstacleTpl<Scalar>::requireOutside(const std::string& name,
                                             const Eigen::Ref<const VectorXs>& x) const {
  checkState(x);
  int deepest = -1;
  Scalar worst = 0;
  for (int i = 0; i < numConstraints(); ++i) {
    const Scalar c = radius_ * radius_ - offset(x, i).squaredNorm();
    if (c > worst) worst = c, deepest = i;
  }
  if (deepest < 0) return;
  const Vector2s position = reference_.col(deepest) + x.template segment<2>(dofs_[deepest]);
  throw InvalidArgument(name + " starts inside the obstacle: node " + std::to_string(deepest) +
                        " at (" + internal::formatValue(position.x()) + ", " +
                        internal::formatValue(position.y()) +
                        ") has C = r_ob^2 - |c_ob - X|^2 = " + internal::formatValue(worst) +
                        " > 0; expected every watched node outside the ball (C <= 0)");
}

template <typename Scalar>
typename BallObstacleTpl<Scalar>::Vector2s BallObstacleTpl<Scalar>::constraintGradient(
    const Eigen::Ref<const VectorXs>& x, int i) const {
  return Scalar(2) * offset(x, i);
}

template <typename Scalar>
typename BallObstacleTpl<Scalar>::SparseMatrixXs BallObstacleTpl<Scalar>::jacobian(
    const Eigen::Ref<const VectorXs>& x) const {
  checkState(x);
  std::vector<Eigen::Triplet<Scalar, int>> triplets;
  triplets.reserve(2 * dofs_.size());
  for (int i = 0; i < numConstraints(); ++i) {
    const Vector2s g = constraintGradient(x, i);
    triplets.emplace_back(i, dofs_[i], g(0));
    triplets.emplace_back(i, dofs_[i] + 1, g(1));
  }
  SparseMatrixXs j(numConstraints(), state_dim_);
  j.setFromTriplets(triplets.begin(), triplets.end());
  return j;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_FEM_BALL_OBSTACLE_HXX_
