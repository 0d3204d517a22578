// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_REDUCED_BALL_OBSTACLE_HPP_
#define KFB_OCP_REDUCED_BALL_OBSTACLE_HPP_

#include <string>

#include <Eigen/Core>

#include "kfb/macros.hpp"
#include "kfb/ocp/ball-obstacle.hpp"
#include "kfb/ocp/fwd.hpp"
#include "kfb/ocp/state-constraints.hpp"

namespace kfb {

/// \brief A ball obstacle seen through a reduced model: the watched points of a full-order
/// BallObstacleTpl move with the reduced position coordinates z (the first k entries of the
/// reduced state), d = T z for a reduction basis T.
///
/// Point i's displacement is d_i(z) = Φ_i z with Φ_i the two rows of T at its position dofs, so
/// with w_i = c_ob − X_i − Φ_i z
/// \f[ C_i(z) = r_{ob}^2 - \|w_i\|^2,\quad \nabla_z C_i = 2\,\Phi_i^\top w_i,\quad
///     \nabla_z^2 C_i = -2\,\Phi_i^\top \Phi_i , \f]
/// O(k) per value and gradient and O(k²) per Hessian, nothing of the full size N. Every
/// constraint reads all k reduced positions (local dimension k): T is dense
/// (docs/math/model-reduction.md §3). At a reduced state whose lift is x = diag(T, T) z it takes
/// the full obstacle's values C_i(x).
template <typename Scalar_>
class ReducedBallObstacleTpl : public StateConstraintsTpl<Scalar_> {
  using Base = StateConstraintsTpl<Scalar_>;

 public:
  using Scalar = Scalar_;
  using typename Base::LocalMatrix;
  using typename Base::LocalVector;
  using typename Base::VectorXs;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector2s = Eigen::Matrix<Scalar, 2, 1>;

  /// \param[in] full the full-order obstacle; its position dofs index the rows of `basis`
  /// \param[in] basis T (positions × k): full positions = T · reduced positions
  /// \param[in] state_dim length of the reduced state (≥ k: its first k entries are z)
  /// \throws InvalidArgument if a watched dof is not a row of T, T has no column, or
  /// state_dim < k
  ReducedBallObstacleTpl(const BallObstacleTpl<Scalar>& full, const MatrixXs& basis, int state_dim);

  const Vector2s& center() const { return center_; }
  Scalar radius() const { return radius_; }
  /// \brief Φ: rows 2i, 2i + 1 are point i's Φ_i (2m × k).
  const MatrixXs& pointBasis() const { return point_basis_; }

  Scalar evaluate(const Eigen::Ref<const VectorXs>& x,
                  int i,
                  LocalVector* gradient,
                  LocalMatrix* hessian) const override;
  /// r_ob²: a point at the centre.
  Scalar supremum() const override { return radius_ * radius_; }
  /// \brief As BallObstacleTpl: β > 0 and β·r_ob² ≤ kMaxPenaltyExponent.
  void requirePenaltySharpness(Scalar beta) const override;

 protected:
  /// Names the deepest point and where it is.
  std::string violation(const Eigen::Ref<const VectorXs>& x, int i, Scalar c) const override;

 private:
  /// X_i + Φ_i z: point i's position.
  Vector2s position(const Eigen::Ref<const VectorXs>& x, int i) const;

  Vector2s center_;
  Scalar radius_;
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic> reference_;
  MatrixXs point_basis_;
};

}  // namespace kfb

#include "kfb/ocp/reduced-ball-obstacle.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::ReducedBallObstacleTpl)

#endif  // KFB_OCP_REDUCED_BALL_OBSTACLE_HPP_
