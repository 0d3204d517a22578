// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEM_EXPONENTIAL_PENALTY_HXX_
#define KFB_FEM_EXPONENTIAL_PENALTY_HXX_

#include <cmath>
#include <vector>

#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
ExponentialPenaltyTpl<Scalar>::ExponentialPenaltyTpl(Obstacle obstacle, Scalar beta)
    : obstacle_(std::move(obstacle)), beta_(beta) {
  requirePositive("obstacle.beta", beta_);
  const Scalar exponent = beta_ * obstacle_.radius() * obstacle_.radius();
  if (!(exponent <= Scalar(kMaxExponent)))
    internal::throwOutOfRange("obstacle.beta * obstacle.radius^2", exponent,
                              "at most " + internal::formatValue(kMaxExponent) +
                                  " (the penalty e^(beta*C) would overflow)");
}

template <typename Scalar>
Scalar ExponentialPenaltyTpl<Scalar>::value(const Eigen::Ref<const VectorXs>& x) const {
  using std::exp;
  using std::sqrt;
  VectorXs c(obstacle_.numConstraints());
  obstacle_.constraints(x, c);
  return (beta_ * c.array()).exp().sum() / sqrt(beta_);
}

template <typename Scalar>
Scalar ExponentialPenaltyTpl<Scalar>::termWeight(const typename Obstacle::Vector2s& offset) const {
  using std::exp;
  using std::sqrt;
  const Scalar r2 = obstacle_.radius() * obstacle_.radius();
  return sqrt(beta_) * exp(beta_ * (r2 - offset.squaredNorm()));
}

template <typename Scalar>
typename ExponentialPenaltyTpl<Scalar>::Obstacle::Vector2s
ExponentialPenaltyTpl<Scalar>::gradientBlock(const Eigen::Ref<const VectorXs>& x, int i) const {
  const auto w = obstacle_.offset(x, i);
  return termWeight(w) * Scalar(2) * w;  // √β e^{βC} ∇C, ∇C = 2w
}

template <typename Scalar>
void ExponentialPenaltyTpl<Scalar>::gradient(const Eigen::Ref<const VectorXs>& x,
                                             Eigen::Ref<VectorXs> g) const {
  requireSize("ExponentialPenalty: state x", x, obstacle_.stateDim());
  requireSize("ExponentialPenalty: output g", g, obstacle_.stateDim());
  g.setZero();
  for (int i = 0; i < obstacle_.numConstraints(); ++i)
    g.template segment<2>(obstacle_.positionDof(i)) += gradientBlock(x, i);
}

template <typename Scalar>
typename ExponentialPenaltyTpl<Scalar>::Matrix2s ExponentialPenaltyTpl<Scalar>::hessianBlock(
    const Eigen::Ref<const VectorXs>& x, int i) const {
  const auto w = obstacle_.offset(x, i);
  const typename Obstacle::Vector2s grad_c = Scalar(2) * w;
  return termWeight(w) * (beta_ * grad_c * grad_c.transpose() + Obstacle::constraintHessian());
}

template <typename Scalar>
typename ExponentialPenaltyTpl<Scalar>::SparseMatrixXs ExponentialPenaltyTpl<Scalar>::hessian(
    const Eigen::Ref<const VectorXs>& x) const {
  requireSize("ExponentialPenalty: state x", x, obstacle_.stateDim());
  std::vector<Eigen::Triplet<Scalar, int>> triplets;
  triplets.reserve(4 * static_cast<std::size_t>(obstacle_.numConstraints()));
  for (int i = 0; i < obstacle_.numConstraints(); ++i) {
    const Matrix2s h = hessianBlock(x, i);
    const int dof = obstacle_.positionDof(i);
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) triplets.emplace_back(dof + a, dof + b, h(a, b));
  }
  const int n = obstacle_.stateDim();
  SparseMatrixXs hess(n, n);
  hess.setFromTriplets(triplets.begin(), triplets.end());
  return hess;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_FEM_EXPONENTIAL_PENALTY_HXX_
