// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_STATE_CONSTRAINTS_HPP_
#define KFB_OCP_STATE_CONSTRAINTS_HPP_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "kfb/macros.hpp"
#include "kfb/ocp/fwd.hpp"

namespace kfb {

/// \brief State constraints C_i(x) ≤ 0, i = 1…m, each depending on a few state entries only —
/// the interface through which the penalty (ExponentialPenaltyTpl), the open-loop solver and the
/// closed loop see a problem's obstacles.
///
/// Constraint i reads the k = localDim() entries x[dof(i, 0)], …, x[dof(i, k − 1)] (its local
/// state); its gradient and Hessian are k-vectors and k × k matrices on those entries, zero
/// elsewhere. The solvers use exactly this locality: the penalty's Hessian is a sum of k × k
/// blocks, so the collocation Jacobian keeps its pattern and the per-node work is O(m k²).
/// Constraints may share entries: those of a reduced model's obstacle all read the same k
/// reduced coordinates (ReducedBallObstacleTpl).
/// Implementations (BallObstacleTpl, BoundConstraintsTpl, or your own) give evaluate(); the base
/// class derives values, the worst constraint, the Jacobian and the feasibility check from it.
/// Constraints are immutable, so one object may be shared by problems and threads.
template <typename Scalar_>
class StateConstraintsTpl {
 public:
  using Scalar = Scalar_;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using SparseMatrixXs = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;
  /// A constraint's local gradient (k) and Hessian (k × k). evaluate() sizes them with
  /// resize(), which keeps the storage of a buffer already of that size: the solvers hold one of
  /// each across all constraints, so their inner loops allocate only on the first constraint.
  using LocalVector = VectorXs;
  using LocalMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  virtual ~StateConstraintsTpl() = default;

  int numConstraints() const { return static_cast<int>(dofs_.size()) / local_dim_; }
  int stateDim() const { return state_dim_; }
  int localDim() const { return local_dim_; }
  /// The state entry that local coordinate `a` (0 ≤ a < k) of constraint i reads.
  int dof(int i, int a) const { return dofs_[std::size_t(i) * std::size_t(local_dim_) + a]; }

  /// \brief C_i(x) and, where asked for (non-null), its gradient and Hessian with respect to the
  /// local state, resized to k and k × k. No size checks: the callers check x once per call of
  /// theirs.
  virtual Scalar evaluate(const Eigen::Ref<const VectorXs>& x,
                          int i,
                          LocalVector* gradient,
                          LocalMatrix* hessian) const = 0;
  /// \brief sup over all states of every C_i, or +∞ if unbounded. A penalty e^{βC} caps β by it.
  virtual Scalar supremum() const;
  /// \brief Requires a penalty sharpness β with β·supremum() ≤ kMaxPenaltyExponent (nothing to
  /// check for unbounded constraints). \throws InvalidArgument naming the parameters involved
  virtual void requirePenaltySharpness(Scalar beta) const;

  /// \brief c = (C_1(x), …, C_m(x)). \throws InvalidArgument for sizes that do not fit
  void values(const Eigen::Ref<const VectorXs>& x, Eigen::Ref<VectorXs> c) const;
  /// \brief max_i C_i(x): ≤ 0 when every constraint holds; −∞ for m = 0.
  Scalar maxConstraint(const Eigen::Ref<const VectorXs>& x) const;
  /// \brief Requires every C_i(x) ≤ 0. A start that violates a constraint has no meaningful
  /// penalised optimum: the penalty there is e^{βC} with βC possibly in the hundreds, so the
  /// solvers would only report overflow or non-convergence.
  /// \throws InvalidArgument naming `name` and the most violated constraint (violation())
  void requireFeasible(const std::string& name, const Eigen::Ref<const VectorXs>& x) const;
  /// \brief The Jacobian ∂C/∂x (m × N, k nonzeros per row).
  SparseMatrixXs jacobian(const Eigen::Ref<const VectorXs>& x) const;

 protected:
  /// \param[in] owner the implementation's name, for messages
  /// \param[in] state_dim N \param[in] local_dim k (1 ≤ k ≤ N)
  /// \param[in] dofs the m·k entries dof(i, a) row by row (each in [0, N))
  /// \throws InvalidArgument on any inconsistency, naming `owner`
  StateConstraintsTpl(const std::string& owner,
                      int state_dim,
                      int local_dim,
                      std::vector<int> dofs);
  /// \brief What the feasibility check says of constraint i violated at x with value c; the
  /// default names i, its entries and C_i.
  virtual std::string violation(const Eigen::Ref<const VectorXs>& x, int i, Scalar c) const;
  /// \throws InvalidArgument naming `what` unless x has N entries
  void requireState(const std::string& what, const Eigen::Ref<const VectorXs>& x) const;

 private:
  int state_dim_, local_dim_;
  std::vector<int> dofs_;
};

/// Constraints are shared, never copied: one object serves every problem and thread.
template <typename Scalar>
using SharedStateConstraints = std::shared_ptr<const StateConstraintsTpl<Scalar>>;

}  // namespace kfb

#include "kfb/ocp/state-constraints.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::StateConstraintsTpl)

#endif  // KFB_OCP_STATE_CONSTRAINTS_HPP_
