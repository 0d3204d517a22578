// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_EXPONENTIAL_PENALTY_HXX_
#define KFB_OCP_EXPONENTIAL_PENALTY_HXX_

#include <cmath>
#include <utility>
#include <vector>

#include "kfb/errors.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
ExponentialPenaltyTpl<Scalar>::ExponentialPenaltyTpl(SharedStateConstraints<Scalar> constraints,
                                                     Scalar beta)
    : constraints_(std::move(constraints)), beta_(beta) {
  if (!constraints_) throw InvalidArgument("ExponentialPenalty: constraints must not be null");
  constraints_->requirePenaltySharpness(beta_);
}

template <typename Scalar>
Scalar ExponentialPenaltyTpl<Scalar>::value(const Eigen::Ref<const VectorXs>& x) const {
  using std::sqrt;
  VectorXs c(constraints_->numConstraints());
  constraints_->values(x, c);
  return (beta_ * c.array()).exp().sum() / sqrt(beta_);
}

template <typename Scalar>
Scalar ExponentialPenaltyTpl<Scalar>::termWeight(Scalar c) const {
  using std::exp;
  using std::sqrt;
  return sqrt(beta_) * exp(beta_ * c);
}

template <typename Scalar>
void ExponentialPenaltyTpl<Scalar>::gradientBlock(const Eigen::Ref<const VectorXs>& x,
                                                  int i,
                                                  LocalVector& g) const {
  const Scalar c = constraints_->evaluate(x, i, &g, nullptr);
  g *= termWeight(c);  // √β e^{βC} ∇C
}

template <typename Scalar>
void ExponentialPenaltyTpl<Scalar>::gradient(const Eigen::Ref<const VectorXs>& x,
                                             Eigen::Ref<VectorXs> g) const {
  const Constraints& cs = *constraints_;
  requireSize("ExponentialPenalty: state x", x, cs.stateDim());
  requireSize("ExponentialPenalty: output g", g, cs.stateDim());
  g.setZero();
  LocalVector block;
  for (int i = 0; i < cs.numConstraints(); ++i) {
    gradientBlock(x, i, block);
    for (int a = 0; a < cs.localDim(); ++a) g(cs.dof(i, a)) += block(a);
  }
}

template <typename Scalar>
void ExponentialPenaltyTpl<Scalar>::hessianBlock(const Eigen::Ref<const VectorXs>& x,
                                                 int i,
                                                 LocalMatrix& h,
                                                 LocalVector& gradient) const {
  const Scalar c = constraints_->evaluate(x, i, &gradient, &h);
  const Scalar weight = termWeight(c);
  const Eigen::Index k = gradient.size();
  // Entry by entry, in place over ∇²C_i: for small k Eigen's run-time-sized outer product costs
  // more than the sum.
  for (Eigen::Index b = 0; b < k; ++b)
    for (Eigen::Index a = 0; a < k; ++a)
      h(a, b) = weight * (beta_ * gradient(a) * gradient(b) + h(a, b));
}

template <typename Scalar>
typename ExponentialPenaltyTpl<Scalar>::SparseMatrixXs ExponentialPenaltyTpl<Scalar>::hessian(
    const Eigen::Ref<const VectorXs>& x) const {
  const Constraints& cs = *constraints_;
  requireSize("ExponentialPenalty: state x", x, cs.stateDim());
  const int k = cs.localDim();
  std::vector<Eigen::Triplet<Scalar, int>> triplets;
  triplets.reserve(std::size_t(k * k) * static_cast<std::size_t>(cs.numConstraints()));
  LocalMatrix h;
  LocalVector scratch;
  for (int i = 0; i < cs.numConstraints(); ++i) {
    hessianBlock(x, i, h, scratch);
    for (int a = 0; a < k; ++a)
      for (int b = 0; b < k; ++b) triplets.emplace_back(cs.dof(i, a), cs.dof(i, b), h(a, b));
  }
  const int n = cs.stateDim();
  SparseMatrixXs hess(n, n);
  hess.setFromTriplets(triplets.begin(), triplets.end());
  return hess;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_OCP_EXPONENTIAL_PENALTY_HXX_
