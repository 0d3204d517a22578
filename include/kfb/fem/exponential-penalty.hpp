// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEM_EXPONENTIAL_PENALTY_HPP_
#define KFB_FEM_EXPONENTIAL_PENALTY_HPP_

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "kfb/fem/ball-obstacle.hpp"
#include "kfb/fem/fwd.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief Exterior exponential penalty of the obstacle constraints (paper eq. 4):
/// \f[ \Pi(x) = \frac{1}{\sqrt\beta} \sum_i e^{\beta C_i(x)}. \f]
///
/// Node-local structure: ∇_{d_i}Π = √β e^{βC_i} ∇C_i and
/// ∇²_{d_i}Π = √β e^{βC_i} (β ∇C_i ∇C_iᵀ + ∇²C_i); constraints that share a dof add up.
template <typename Scalar_>
class ExponentialPenaltyTpl {
 public:
  using Scalar = Scalar_;
  using Obstacle = BallObstacleTpl<Scalar>;
  using VectorXs = typename Obstacle::VectorXs;
  using Matrix2s = typename Obstacle::Matrix2s;
  using SparseMatrixXs = typename Obstacle::SparseMatrixXs;

  /// Largest admitted β·r_ob²: since C_i ≤ r_ob², e^{β r_ob²} bounds every term, and the
  /// Hessian's β² e^{βC} must stay far from overflow.
  static constexpr double kMaxExponent = 300.0;

  /// \param[in] obstacle constraints
  /// \param[in] beta penalty sharpness β (> 0, β·r_ob² ≤ kMaxExponent); config `obstacle.beta`
  ExponentialPenaltyTpl(Obstacle obstacle, Scalar beta);

  const Obstacle& obstacle() const { return obstacle_; }
  Scalar beta() const { return beta_; }

  /// \brief Π(x). \param[in] x state (size N)
  Scalar value(const Eigen::Ref<const VectorXs>& x) const;
  /// \brief g = ∇Π(x) (size N, nonzero only on the constrained dofs).
  void gradient(const Eigen::Ref<const VectorXs>& x, Eigen::Ref<VectorXs> g) const;
  /// \brief ∇²Π(x) (N × N sparse, 2 × 2 blocks on the constrained dofs).
  SparseMatrixXs hessian(const Eigen::Ref<const VectorXs>& x) const;
  /// \brief Contribution of constraint i alone to ∇²Π, on dofs (dof_i, dof_i + 1).
  Matrix2s hessianBlock(const Eigen::Ref<const VectorXs>& x, int i) const;
  /// \brief Contribution of constraint i alone to ∇Π, on dofs (dof_i, dof_i + 1).
  typename Obstacle::Vector2s gradientBlock(const Eigen::Ref<const VectorXs>& x, int i) const;

 private:
  /// √β e^{βC_i(x)}: the factor shared by term i's gradient and Hessian.
  Scalar termWeight(const typename Obstacle::Vector2s& offset) const;

  Obstacle obstacle_;
  Scalar beta_;
};

}  // namespace kfb

#include "kfb/fem/exponential-penalty.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::ExponentialPenaltyTpl)

#endif  // KFB_FEM_EXPONENTIAL_PENALTY_HPP_
