// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_BALL_OBSTACLE_HXX_
#define KFB_OCP_BALL_OBSTACLE_HXX_

#include <string>

#include "kfb/errors.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {
namespace internal {

/// The state entries of the points: (dof_i, dof_i + 1) for each i.
inline std::vector<int> pointDofs(const std::vector<int>& position_dofs) {
  std::vector<int> dofs;
  dofs.reserve(2 * position_dofs.size());
  for (const int d : position_dofs) dofs.insert(dofs.end(), {d, d + 1});
  return dofs;
}

/// β > 0 and β·r_ob² ≤ kMaxPenaltyExponent, named by the config keys.
template <typename Scalar>
void requireBallPenaltySharpness(Scalar beta, Scalar radius) {
  requirePositive("obstacle.beta", beta);
  requirePenaltyExponent("obstacle.beta * obstacle.radius^2", beta * radius * radius);
}

/// What the feasibility check says of watched node i at `position` with C_i = c > 0.
template <typename Scalar>
std::string ballViolation(int i, const Eigen::Matrix<Scalar, 2, 1>& position, Scalar c) {
  return " starts inside the obstacle: node " + std::to_string(i) + " at (" +
         formatValue(position.x()) + ", " + formatValue(position.y()) +
         ") has C = r_ob^2 - |c_ob - X|^2 = " + formatValue(c) +
         " > 0; expected every watched node outside the ball (C <= 0)";
}

}  // namespace internal

template <typename Scalar>
BallObstacleTpl<Scalar>::BallObstacleTpl(const Vector2s& center,
                                         Scalar radius,
                                         const Matrix2Xs& reference_positions,
                                         const std::vector<int>& position_dofs,
                                         int state_dim)
    : Base("BallObstacle", state_dim, 2, internal::pointDofs(position_dofs)),
      center_(center),
      radius_(radius),
      reference_(reference_positions) {
  requireAllFinite("obstacle.center", center_);
  requirePositive("obstacle.radius", radius_);
  requireAllFinite("BallObstacle: reference_positions", reference_);
  if (reference_.cols() != static_cast<Eigen::Index>(position_dofs.size()))
    throw InvalidArgument("BallObstacle: " + std::to_string(reference_.cols()) +
                          " reference positions but " + std::to_string(position_dofs.size()) +
                          " position dofs");
}

template <typename Scalar>
Scalar BallObstacleTpl<Scalar>::evaluate(const Eigen::Ref<const VectorXs>& x,
                                         int i,
                                         LocalVector* gradient,
                                         LocalMatrix* hessian) const {
  const Vector2s w = offset(x, i);
  // Entry by entry: GCC 12 compiles Eigen's copy of a fixed 2-vector into a run-time-sized one
  // to an 8-wide AVX-512 load and warns (-Warray-bounds), though the size is checked at run time.
  if (gradient) {
    gradient->resize(2);
    (*gradient)(0) = Scalar(2) * w(0);
    (*gradient)(1) = Scalar(2) * w(1);
  }
  if (hessian) {
    hessian->setZero(2, 2);
    (*hessian)(0, 0) = (*hessian)(1, 1) = Scalar(-2);
  }
  return radius_ * radius_ - w.squaredNorm();
}

template <typename Scalar>
void BallObstacleTpl<Scalar>::requirePenaltySharpness(Scalar beta) const {
  internal::requireBallPenaltySharpness(beta, radius_);
}

template <typename Scalar>
std::string BallObstacleTpl<Scalar>::violation(const Eigen::Ref<const VectorXs>& x,
                                               int i,
                                               Scalar c) const {
  return internal::ballViolation<Scalar>(
      i, reference_.col(i) + x.template segment<2>(positionDof(i)), c);
}

}  // namespace kfb
/// \endcond

#endif  // KFB_OCP_BALL_OBSTACLE_HXX_
