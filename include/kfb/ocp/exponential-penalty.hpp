// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_EXPONENTIAL_PENALTY_HPP_
#define KFB_OCP_EXPONENTIAL_PENALTY_HPP_

#include <memory>
#include <type_traits>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "kfb/macros.hpp"
#include "kfb/ocp/fwd.hpp"
#include "kfb/ocp/state-constraints.hpp"
#include "kfb/validation.hpp"

namespace kfb {

/// \brief Exterior exponential penalty of state constraints C_i(x) ≤ 0 (paper eq. 4):
/// \f[ \Pi(x) = \frac{1}{\sqrt\beta} \sum_i e^{\beta C_i(x)}. \f]
///
/// Local structure: on the entries constraint i reads, ∇Π gets √β e^{βC_i} ∇C_i and ∇²Π gets
/// √β e^{βC_i} (β ∇C_i ∇C_iᵀ + ∇²C_i); constraints that share an entry add up.
template <typename Scalar_>
class ExponentialPenaltyTpl {
 public:
  using Scalar = Scalar_;
  using Constraints = StateConstraintsTpl<Scalar>;
  using VectorXs = typename Constraints::VectorXs;
  using LocalVector = typename Constraints::LocalVector;
  using LocalMatrix = typename Constraints::LocalMatrix;
  using SparseMatrixXs = typename Constraints::SparseMatrixXs;

  /// Largest admitted β·sup C (see kMaxPenaltyExponent).
  static constexpr double kMaxExponent = kMaxPenaltyExponent;

  /// \param[in] constraints the constraints (not null; shared, never copied)
  /// \param[in] beta penalty sharpness β (constraints->requirePenaltySharpness(β) must hold; for
  /// the ball: β > 0, β·r_ob² ≤ kMaxExponent, config `obstacle.beta`)
  ExponentialPenaltyTpl(SharedStateConstraints<Scalar> constraints, Scalar beta);
  /// \brief The same for constraints given by value (a BallObstacleTpl, BoundConstraintsTpl, …).
  template <typename Derived,
            typename = std::enable_if_t<std::is_base_of_v<Constraints, std::decay_t<Derived>>>>
  ExponentialPenaltyTpl(Derived&& constraints, Scalar beta)
      : ExponentialPenaltyTpl(
            std::make_shared<const std::decay_t<Derived>>(std::forward<Derived>(constraints)),
            beta) {}

  const Constraints& constraints() const { return *constraints_; }
  const SharedStateConstraints<Scalar>& sharedConstraints() const { return constraints_; }
  Scalar beta() const { return beta_; }
  /// \brief The penalty of the same constraints at another sharpness (the β continuation).
  ExponentialPenaltyTpl withBeta(Scalar beta) const { return {constraints_, beta}; }

  /// \brief Π(x). \param[in] x state (size N)
  Scalar value(const Eigen::Ref<const VectorXs>& x) const;
  /// \brief g = ∇Π(x) (size N, nonzero only on the constrained entries).
  void gradient(const Eigen::Ref<const VectorXs>& x, Eigen::Ref<VectorXs> g) const;
  /// \brief ∇²Π(x) (N × N sparse, k × k blocks on the constrained entries).
  SparseMatrixXs hessian(const Eigen::Ref<const VectorXs>& x) const;
  /// \brief Contribution of constraint i alone to ∇²Π, on its entries dof(i, ·), into `h`
  /// (k × k); `gradient` is scratch for ∇C_i. Both keep their storage from call to call.
  void hessianBlock(const Eigen::Ref<const VectorXs>& x,
                    int i,
                    LocalMatrix& h,
                    LocalVector& gradient) const;
  /// \brief Contribution of constraint i alone to ∇Π, on its entries dof(i, ·), into `g` (k).
  void gradientBlock(const Eigen::Ref<const VectorXs>& x, int i, LocalVector& g) const;

 private:
  /// √β e^{βC}: the factor shared by a term's gradient and Hessian.
  Scalar termWeight(Scalar c) const;

  SharedStateConstraints<Scalar> constraints_;
  Scalar beta_;
};

}  // namespace kfb

#include "kfb/ocp/exponential-penalty.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::ExponentialPenaltyTpl)

#endif  // KFB_OCP_EXPONENTIAL_PENALTY_HPP_
