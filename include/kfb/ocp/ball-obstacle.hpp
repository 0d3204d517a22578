// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_BALL_OBSTACLE_HPP_
#define KFB_OCP_BALL_OBSTACLE_HPP_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "kfb/macros.hpp"
#include "kfb/ocp/fwd.hpp"
#include "kfb/ocp/state-constraints.hpp"

namespace kfb {

/// \brief A ball (disc) in the plane that points of a deformable body must stay out of.
///
/// Constraint i watches one point with reference position X_i whose displacement d_i(x) is the
/// pair of state entries x[dof_i], x[dof_i + 1]:
/// \f[ C_i(x) = r_{ob}^2 - \| c_{ob} - (X_i + d_i(x)) \|^2 , \f]
/// positive when the point is inside the ball (docs/benchmark.md §4). With w_i = c_ob − X_i − d_i,
/// ∇_{d_i} C_i = 2 w_i and ∇²_{d_i} C_i = −2 I₂ (local dimension 2). The GST benchmark's
/// obstacle is makeGstObstacle() (kfb/ocp/gst-ocp.hpp).
template <typename Scalar_>
class BallObstacleTpl : public StateConstraintsTpl<Scalar_> {
  using Base = StateConstraintsTpl<Scalar_>;

 public:
  using Scalar = Scalar_;
  using typename Base::LocalMatrix;
  using typename Base::LocalVector;
  using typename Base::VectorXs;
  using Vector2s = Eigen::Matrix<Scalar, 2, 1>;
  using Matrix2s = Eigen::Matrix<Scalar, 2, 2>;
  using Matrix2Xs = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>;

  /// \param[in] center ball centre c_ob (finite)
  /// \param[in] radius ball radius r_ob (> 0)
  /// \param[in] reference_positions X_i (2 × m)
  /// \param[in] position_dofs dof_i for each point (size m; 0 ≤ dof_i, dof_i + 1 < state_dim)
  /// \param[in] state_dim length N of the state x
  /// \throws InvalidArgument on any inconsistency, naming `obstacle.center`/`obstacle.radius`.
  BallObstacleTpl(const Vector2s& center,
                  Scalar radius,
                  const Matrix2Xs& reference_positions,
                  const std::vector<int>& position_dofs,
                  int state_dim);

  const Vector2s& center() const { return center_; }
  Scalar radius() const { return radius_; }
  int positionDof(int i) const { return this->dof(i, 0); }
  const Matrix2Xs& referencePositions() const { return reference_; }

  Scalar evaluate(const Eigen::Ref<const VectorXs>& x,
                  int i,
                  LocalVector* gradient,
                  LocalMatrix* hessian) const override;
  /// r_ob²: a point at the centre.
  Scalar supremum() const override { return radius_ * radius_; }
  /// \brief β > 0 and β·r_ob² ≤ kMaxPenaltyExponent, named by the config keys obstacle.beta,
  /// obstacle.radius.
  void requirePenaltySharpness(Scalar beta) const override;

  /// \brief ∇_{d_i} C_i(x) = 2 w_i, the only nonzero part of ∇C_i.
  Vector2s constraintGradient(const Eigen::Ref<const VectorXs>& x, int i) const {
    return Scalar(2) * offset(x, i);
  }
  /// \brief ∇²_{d_i} C_i = −2 I₂, the only nonzero part of ∇²C_i (constant).
  static Matrix2s constraintHessian() { return Scalar(-2) * Matrix2s::Identity(); }
  /// \brief w_i = c_ob − X_i − d_i(x).
  Vector2s offset(const Eigen::Ref<const VectorXs>& x, int i) const {
    return center_ - reference_.col(i) - x.template segment<2>(positionDof(i));
  }

 protected:
  /// Names the deepest point and where it is.
  std::string violation(const Eigen::Ref<const VectorXs>& x, int i, Scalar c) const override;

 private:
  Vector2s center_;
  Scalar radius_;
  Matrix2Xs reference_;
};

}  // namespace kfb

#include "kfb/ocp/ball-obstacle.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::BallObstacleTpl)

#endif  // KFB_OCP_BALL_OBSTACLE_HPP_
