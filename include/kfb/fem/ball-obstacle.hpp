// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEM_BALL_OBSTACLE_HPP_
#define KFB_FEM_BALL_OBSTACLE_HPP_

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "kfb/fem/fwd.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief Ball obstacle constraints on the nodes of a deformable body.
///
/// Constraint i watches one node with reference position X_i whose displacement d_i(x) is the
/// pair of state entries x[dof_i], x[dof_i + 1]:
/// \f[ C_i(x) = r_{ob}^2 - \| c_{ob} - (X_i + d_i(x)) \|^2 , \f]
/// positive when the node is inside the ball (docs/benchmark.md §4). With w_i = c_ob − X_i − d_i,
/// ∇_{d_i} C_i = 2 w_i and ∇²_{d_i} C_i = −2 I₂; all other derivatives vanish.
template <typename Scalar_>
class BallObstacleTpl {
 public:
  using Scalar = Scalar_;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Vector2s = Eigen::Matrix<Scalar, 2, 1>;
  using Matrix2s = Eigen::Matrix<Scalar, 2, 2>;
  using Matrix2Xs = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>;
  using SparseMatrixXs = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;

  /// \param[in] center ball centre c_ob (finite)
  /// \param[in] radius ball radius r_ob (> 0)
  /// \param[in] reference_positions X_i (2 × m)
  /// \param[in] position_dofs dof_i for each node (size m; 0 ≤ dof_i, dof_i + 1 < state_dim)
  /// \param[in] state_dim length N of the state x
  /// \throws InvalidArgument on any inconsistency, naming `obstacle.center`/`obstacle.radius`.
  BallObstacleTpl(const Vector2s& center,
                  Scalar radius,
                  const Matrix2Xs& reference_positions,
                  std::vector<int> position_dofs,
                  int state_dim);

  int numConstraints() const { return static_cast<int>(dofs_.size()); }
  int stateDim() const { return state_dim_; }
  const Vector2s& center() const { return center_; }
  Scalar radius() const { return radius_; }
  int positionDof(int i) const { return dofs_[i]; }
  const Matrix2Xs& referencePositions() const { return reference_; }

  /// \brief c = (C_1(x), …, C_m(x)). \param[in] x state (size N) \param[out] c size m
  void constraints(const Eigen::Ref<const VectorXs>& x, Eigen::Ref<VectorXs> c) const;
  /// \brief max_i C_i(x): the penetration depth measure (≤ 0: no node inside).
  Scalar maxConstraint(const Eigen::Ref<const VectorXs>& x) const;
  /// \brief Requires every watched node of x outside the ball (max_i C_i(x) ≤ 0). A start state
  /// inside the obstacle has no meaningful penalised optimum: the exponential penalty there is
  /// e^{β C} with β C in the hundreds, so solvers would only report overflow or non-convergence.
  /// \throws InvalidArgument naming `name`, the deepest node and its C_i.
  void requireOutside(const std::string& name, const Eigen::Ref<const VectorXs>& x) const;
  /// \brief ∇_{d_i} C_i(x) = 2 w_i, the only nonzero part of ∇C_i.
  Vector2s constraintGradient(const Eigen::Ref<const VectorXs>& x, int i) const;
  /// \brief ∇²_{d_i} C_i = −2 I₂, the only nonzero part of ∇²C_i (constant).
  static Matrix2s constraintHessian() { return Scalar(-2) * Matrix2s::Identity(); }
  /// \brief Jacobian ∂C/∂x (m × N, two nonzeros per row).
  SparseMatrixXs jacobian(const Eigen::Ref<const VectorXs>& x) const;

  /// \brief w_i = c_ob − X_i − d_i(x).
  Vector2s offset(const Eigen::Ref<const VectorXs>& x, int i) const {
    return center_ - reference_.col(i) - x.template segment<2>(dofs_[i]);
  }

 private:
  void checkState(const Eigen::Ref<const VectorXs>& x) const;

  Vector2s center_;
  Scalar radius_;
  Matrix2Xs reference_;
  std::vector<int> dofs_;
  int state_dim_;
};

}  // namespace kfb

#include "kfb/fem/ball-obstacle.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::BallObstacleTpl)

#endif  // KFB_FEM_BALL_OBSTACLE_HPP_
