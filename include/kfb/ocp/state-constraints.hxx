// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_STATE_CONSTRAINTS_HXX_
#define KFB_OCP_STATE_CONSTRAINTS_HXX_

#include <limits>
#include <string>
#include <utility>

#include "kfb/errors.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
StateConstraintsTpl<Scalar>::StateConstraintsTpl(const std::string& owner,
                                                 int state_dim,
                                                 int local_dim,
                                                 std::vector<int> dofs)
    : state_dim_(state_dim), local_dim_(local_dim), dofs_(std::move(dofs)) {
  if (state_dim_ < 1) internal::throwOutOfRange(owner + ": state_dim", state_dim_, ">= 1");
  if (local_dim_ < 1 || local_dim_ > state_dim_)
    internal::throwOutOfRange(owner + ": local dimension", local_dim_,
                              "1 <= k <= N = " + std::to_string(state_dim_));
  if (dofs_.size() % std::size_t(local_dim_) != 0)
    throw InvalidArgument(owner + ": " + std::to_string(dofs_.size()) +
                          " dofs are not a whole number of constraints of " +
                          std::to_string(local_dim_) + " entries");
  for (const int d : dofs_)
    if (d < 0 || d >= state_dim_)
      internal::throwOutOfRange(owner + ": constrained state entry", d,
                                "0 <= entry < N = " + std::to_string(state_dim_));
}

template <typename Scalar>
Scalar StateConstraintsTpl<Scalar>::supremum() const {
  return std::numeric_limits<Scalar>::infinity();
}

template <typename Scalar>
void StateConstraintsTpl<Scalar>::requirePenaltySharpness(Scalar beta) const {
  requirePositive("penalty beta", beta);
  const Scalar sup = supremum();
  if (sup < std::numeric_limits<Scalar>::infinity())
    requirePenaltyExponent("penalty beta * sup C", beta * sup);
}

template <typename Scalar>
void StateConstraintsTpl<Scalar>::requireState(const std::string& what,
                                               const Eigen::Ref<const VectorXs>& x) const {
  requireSize(what, x, state_dim_);
}

template <typename Scalar>
void StateConstraintsTpl<Scalar>::values(const Eigen::Ref<const VectorXs>& x,
                                         Eigen::Ref<VectorXs> c) const {
  requireState("state constraints: state x", x);
  requireSize("state constraints: output c", c, numConstraints());
  for (int i = 0; i < numConstraints(); ++i) c(i) = evaluate(x, i, nullptr, nullptr);
}

template <typename Scalar>
Scalar StateConstraintsTpl<Scalar>::maxConstraint(const Eigen::Ref<const VectorXs>& x) const {
  requireState("state constraints: state x", x);
  Scalar worst = -std::numeric_limits<Scalar>::infinity();
  for (int i = 0; i < numConstraints(); ++i) {
    const Scalar c = evaluate(x, i, nullptr, nullptr);
    if (c > worst) worst = c;
  }
  return worst;
}

template <typename Scalar>
void StateConstraintsTpl<Scalar>::requireFeasible(const std::string& name,
                                                  const Eigen::Ref<const VectorXs>& x) const {
  requireState(name, x);
  int deepest = -1;
  Scalar worst = 0;
  for (int i = 0; i < numConstraints(); ++i) {
    const Scalar c = evaluate(x, i, nullptr, nullptr);
    if (c > worst) worst = c, deepest = i;
  }
  if (deepest >= 0) throw InvalidArgument(name + violation(x, deepest, worst));
}

template <typename Scalar>
std::string StateConstraintsTpl<Scalar>::violation(const Eigen::Ref<const VectorXs>&,
                                                   int i,
                                                   Scalar c) const {
  std::string entries;
  for (int a = 0; a < local_dim_; ++a) entries += (a ? ", " : "") + std::to_string(dof(i, a));
  return " violates state constraint " + std::to_string(i) + " (on state entries " + entries +
         "): C = " + internal::formatValue(c) + " > 0; expected every C_i <= 0";
}

template <typename Scalar>
typename StateConstraintsTpl<Scalar>::SparseMatrixXs StateConstraintsTpl<Scalar>::jacobian(
    const Eigen::Ref<const VectorXs>& x) const {
  requireState("state constraints: state x", x);
  std::vector<Eigen::Triplet<Scalar, int>> triplets;
  triplets.reserve(dofs_.size());
  LocalVector g(local_dim_);
  for (int i = 0; i < numConstraints(); ++i) {
    evaluate(x, i, &g, nullptr);
    for (int a = 0; a < local_dim_; ++a) triplets.emplace_back(i, dof(i, a), g(a));
  }
  SparseMatrixXs j(numConstraints(), state_dim_);
  j.setFromTriplets(triplets.begin(), triplets.end());
  return j;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_OCP_STATE_CONSTRAINTS_HXX_
