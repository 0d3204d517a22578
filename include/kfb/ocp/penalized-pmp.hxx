// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_PENALIZED_PMP_HXX_
#define KFB_OCP_PENALIZED_PMP_HXX_

#include <algorithm>
#include <numeric>

#include <Eigen/Cholesky>

#include "kfb/errors.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
PenalizedPmpProblemTpl<Scalar>::PenalizedPmpProblemTpl(const GstModelTpl<Scalar>& model,
                                                       bool with_obstacle)
    : PenalizedPmpProblemTpl(makeGstOcp(model), with_obstacle) {}

template <typename Scalar>
PenalizedPmpProblemTpl<Scalar>::PenalizedPmpProblemTpl(const DescriptorOcpTpl<Scalar>& ocp,
                                                       bool with_obstacle)
    : n_(static_cast<int>(ocp.stateDim())),
      with_obstacle_(with_obstacle && ocp.hasConstraints()),
      e_(ocp.E()),
      a_(ocp.A()),
      at_(ocp.A().transpose()),
      q_(ocp.Q()),
      d_(ocp.D()),
      r_(ocp.R()),
      terminal_cost_(ocp.terminalCost()) {
  if (ocp.hasConstraints()) penalty_ = ocp.penalty();
  r_inv_ = r_.llt().solve(MatrixXs::Identity(r_.rows(), r_.cols()));
  half_gain_ = Scalar(0.5) * r_inv_ * MatrixXs(d_.transpose());
  const int n = n_;
  std::vector<Eigen::Triplet<Scalar, int>> t;
  for (int c = 0; c < n; ++c) {
    for (typename SparseMatrixXs::InnerIterator it(e_, c); it; ++it)
      t.emplace_back(static_cast<int>(it.row()), c, it.value());
  }
  for (int c = 0; c < n; ++c)
    for (typename SparseMatrixXs::InnerIterator it(e_, c); it; ++it)
      t.emplace_back(n + c, n + static_cast<int>(it.row()), it.value());  // Eᵀ
  mass_.resize(2 * n, 2 * n);
  mass_.setFromTriplets(t.begin(), t.end());
  mass_.makeCompressed();

  // Constant Jacobian part: [[A, −½DR⁻¹Dᵀ], [−2Q, −Aᵀ]], plus zero slots for the penalty blocks.
  t.clear();
  for (int c = 0; c < n; ++c) {
    for (typename SparseMatrixXs::InnerIterator it(a_, c); it; ++it)
      t.emplace_back(static_cast<int>(it.row()), c, it.value());
    for (typename SparseMatrixXs::InnerIterator it(at_, c); it; ++it)
      t.emplace_back(n + static_cast<int>(it.row()), n + c, -it.value());
    for (typename SparseMatrixXs::InnerIterator it(q_, c); it; ++it)
      t.emplace_back(n + static_cast<int>(it.row()), c, Scalar(-2) * it.value());
  }
  const MatrixXs s = MatrixXs(d_) * half_gain_;  // ½ D R⁻¹ Dᵀ: nonzero only on the D rows
  for (int c = 0; c < n; ++c)
    for (int r = 0; r < n; ++r)
      if (s(r, c) != Scalar(0)) t.emplace_back(r, n + c, -s(r, c));
  // The penalty's slots are in the pattern even when it is off (with_obstacle false), so that
  // both problems of a solver share one sparsity pattern.
  const int constraints = penalty_ ? penalty_->constraints().numConstraints() : 0;
  const int k = penalty_ ? penalty_->constraints().localDim() : 0;
  auto dof = [&](int i, int a) { return penalty_->constraints().dof(i, a); };
  for (int i = 0; i < constraints; ++i)
    for (int a = 0; a < k; ++a)
      for (int b = 0; b < k; ++b) t.emplace_back(n + dof(i, a), dof(i, b), Scalar(0));
  jac_template_.resize(2 * n, 2 * n);
  jac_template_.setFromTriplets(t.begin(), t.end());
  jac_template_.makeCompressed();
  penalty_slots_.clear();
  for (int i = 0; i < constraints; ++i)
    for (int a = 0; a < k; ++a)
      for (int b = 0; b < k; ++b) {
        const int col = dof(i, b);
        const int row = n + dof(i, a);
        const int* begin = jac_template_.innerIndexPtr() + jac_template_.outerIndexPtr()[col];
        const int* end = jac_template_.innerIndexPtr() + jac_template_.outerIndexPtr()[col + 1];
        penalty_slots_.push_back(
            static_cast<int>(std::lower_bound(begin, end, row) - jac_template_.innerIndexPtr()));
      }
  if (!with_obstacle_) return;
  // The varying block lives on the distinct constrained entries; constraints that share entries
  // (a reduced model's obstacle) add into the same rows and columns.
  std::vector<int> position(std::size_t(n), -1);
  for (int i = 0; i < constraints; ++i)
    for (int a = 0; a < k; ++a) {
      int& slot = position[std::size_t(dof(i, a))];
      if (slot < 0) {
        slot = static_cast<int>(varying_cols_.size());
        varying_rows_.push_back(n + dof(i, a));
        varying_cols_.push_back(dof(i, a));
      }
      varying_index_.push_back(slot);
    }
}

template <typename Scalar>
const typename PenalizedPmpProblemTpl<Scalar>::Penalty& PenalizedPmpProblemTpl<Scalar>::penalty()
    const {
  if (!penalty_) throw InvalidArgument("penalised PMP: the problem has no state constraints");
  return *penalty_;
}

template <typename Scalar>
void PenalizedPmpProblemTpl<Scalar>::setPenaltyBeta(Scalar beta) {
  penalty_ = penalty().withBeta(beta);
}

template <typename Scalar>
void PenalizedPmpProblemTpl<Scalar>::rhs(Scalar,
                                         const Eigen::Ref<const VectorXs>& w,
                                         Eigen::Ref<VectorXs> g) const {
  const int n = n_;
  const auto x = w.head(n);
  const auto lambda = w.tail(n);
  g.head(n).noalias() = a_ * x;
  g.head(n).noalias() -= d_ * (half_gain_ * lambda);  // ½ R⁻¹ Dᵀλ = −u*
  auto tail = g.tail(n);
  if (with_obstacle_) {
    penalty_->gradient(x, tail);
    tail = -tail;
  } else {
    tail.setZero();
  }
  tail.noalias() -= Scalar(2) * (q_ * x);
  tail.noalias() -= at_ * lambda;
}

template <typename Scalar>
void PenalizedPmpProblemTpl<Scalar>::jacobian(Scalar,
                                              const Eigen::Ref<const VectorXs>& w,
                                              SparseMatrixXs& j) const {
  const bool same = j.rows() == jac_template_.rows() && j.isCompressed() &&
                    j.nonZeros() == jac_template_.nonZeros() &&
                    std::equal(j.outerIndexPtr(), j.outerIndexPtr() + j.cols() + 1,
                               jac_template_.outerIndexPtr());
  if (same)
    std::copy(jac_template_.valuePtr(), jac_template_.valuePtr() + jac_template_.nonZeros(),
              j.valuePtr());
  else
    j = jac_template_;
  if (!with_obstacle_) return;
  const auto x = w.head(n_);
  Scalar* values = j.valuePtr();
  const int k = penalty_->constraints().localDim();
  const int* slot = penalty_slots_.data();
  typename Penalty::LocalMatrix h;
  typename Penalty::LocalVector scratch;
  for (int i = 0; i < penalty_->constraints().numConstraints(); ++i) {
    penalty_->hessianBlock(x, i, h, scratch);
    for (int a = 0; a < k; ++a)
      for (int b = 0; b < k; ++b) values[*slot++] -= h(a, b);
  }
}

template <typename Scalar>
void PenalizedPmpProblemTpl<Scalar>::varyingJacobian(Scalar,
                                                     const Eigen::Ref<const VectorXs>& w,
                                                     Eigen::Ref<MatrixXs> h) const {
  h.setZero();
  if (!with_obstacle_) return;
  const auto x = w.head(n_);
  const int k = penalty_->constraints().localDim();
  const int* index = varying_index_.data();
  typename Penalty::LocalMatrix block;
  typename Penalty::LocalVector scratch;
  for (int i = 0; i < penalty_->constraints().numConstraints(); ++i, index += k) {
    penalty_->hessianBlock(x, i, block, scratch);
    for (int b = 0; b < k; ++b)
      for (int a = 0; a < k; ++a) h(index[a], index[b]) -= block(a, b);
  }
}

template <typename Scalar>
typename PenalizedPmpProblemTpl<Scalar>::Conditions
PenalizedPmpProblemTpl<Scalar>::boundaryConditions(const VectorXs& x0) const {
  requireSize("x0", x0, n_);
  requireAllFinite("x0", x0);
  std::vector<int> left(n_), right(n_);
  std::iota(left.begin(), left.end(), 0);
  std::iota(right.begin(), right.end(), n_);
  Conditions conditions = Conditions::fixComponents(2 * n_, left, x0, right, VectorXs::Zero(n_));
  if (terminal_cost_.size() == 0) return conditions;
  // p(T) = ∇ₓ x(T)ᵀ S x(T) = 2 S x(T), with p = Eᵀλ: −2 S x(T) + Eᵀ λ(T) = 0.
  std::vector<Eigen::Triplet<Scalar, int>> t;
  for (int c = 0; c < n_; ++c)
    for (int r = 0; r < n_; ++r)
      if (terminal_cost_(r, c) != Scalar(0))
        t.emplace_back(r, c, Scalar(-2) * terminal_cost_(r, c));
  for (int c = 0; c < n_; ++c)
    for (typename SparseMatrixXs::InnerIterator it(e_, c); it; ++it)
      t.emplace_back(c, n_ + static_cast<int>(it.row()), it.value());  // Eᵀ
  conditions.right.resize(n_, 2 * n_);
  conditions.right.setFromTriplets(t.begin(), t.end());
  return conditions;
}

template <typename Scalar>
typename PenalizedPmpProblemTpl<Scalar>::VectorXs PenalizedPmpProblemTpl<Scalar>::control(
    const Eigen::Ref<const VectorXs>& w) const {
  return -(half_gain_ * w.tail(n_));
}

template <typename Scalar>
typename PenalizedPmpProblemTpl<Scalar>::VectorXs PenalizedPmpProblemTpl<Scalar>::costate(
    const Eigen::Ref<const VectorXs>& w) const {
  return e_.transpose() * w.tail(n_);
}

template <typename Scalar>
Scalar PenalizedPmpProblemTpl<Scalar>::runningCost(const Eigen::Ref<const VectorXs>& x,
                                                   const Eigen::Ref<const VectorXs>& u) const {
  Scalar cost = x.dot(q_ * x) + u.dot(r_ * u);
  if (with_obstacle_) cost += penalty_->value(x);
  return cost;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_OCP_PENALIZED_PMP_HXX_
