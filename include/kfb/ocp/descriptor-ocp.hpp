// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_DESCRIPTOR_OCP_HPP_
#define KFB_OCP_DESCRIPTOR_OCP_HPP_

#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "kfb/macros.hpp"
#include "kfb/ocp/descriptor-lu.hpp"
#include "kfb/ocp/exponential-penalty.hpp"
#include "kfb/ocp/fwd.hpp"

namespace kfb {

/// \brief The optimal control problem of paper eqs. (1)–(4), (17)–(19) for a linear descriptor
/// system, knowing nothing of meshes:
/// \f[ \min_u \int_0^T x^\top Q x + u^\top R u + \Pi(x)\,dt \;[+\, x(T)^\top S x(T)]
///     \quad\text{s.t.}\quad E\dot x = A x + D u,\; x(0) = x_0, \f]
/// where Π is the exterior exponential penalty (eq. 4) of the state constraints C_i(x) ≤ 0
/// (StateConstraintsTpl: a BallObstacleTpl, BoundConstraintsTpl or your own), if the problem
/// has any, and the terminal cost only if one is given (withTerminalCost()). E must be invertible
/// (an ODE in descriptor form), Q symmetric positive semidefinite, R symmetric positive definite.
/// Its solvers: LqrTpl (the problem without constraints on [0, ∞)), OpenLoopSolverTpl (the
/// penalised problem on [0, T] by the maximum principle), and the closed loop of
/// ClosedLoopSimulator.
///
/// The GST benchmark's problem is makeGstOcp() of its model (kfb/ocp/gst-ocp.hpp).
template <typename Scalar_>
class DescriptorOcpTpl {
 public:
  using Scalar = Scalar_;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using SparseMatrixXs = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;
  using Penalty = ExponentialPenaltyTpl<Scalar>;
  using Constraints = StateConstraintsTpl<Scalar>;

  /// \param[in] e E (N × N)  \param[in] a A (N × N)  \param[in] d D (N × m)
  /// \param[in] q Q (N × N, symmetric)  \param[in] r R (m × m, symmetric positive definite)
  /// \param[in] horizon T (> 0) of the finite-horizon problem
  /// \param[in] penalty the state constraints with their penalty (on N states), or none
  /// \throws InvalidArgument naming the matrix whose size or entries do not fit, or a singular E.
  DescriptorOcpTpl(SparseMatrixXs e,
                   SparseMatrixXs a,
                   SparseMatrixXs d,
                   SparseMatrixXs q,
                   MatrixXs r,
                   Scalar horizon,
                   std::optional<Penalty> penalty = std::nullopt);

  Eigen::Index stateDim() const { return e_.rows(); }
  Eigen::Index controlDim() const { return d_.cols(); }
  const SparseMatrixXs& E() const { return e_; }
  const SparseMatrixXs& A() const { return a_; }
  const SparseMatrixXs& D() const { return d_; }
  const SparseMatrixXs& Q() const { return q_; }
  const MatrixXs& R() const { return r_; }
  Scalar horizon() const { return horizon_; }
  /// \brief The same problem on [0, T'] (the time that remains of a plan, say); E's LU is shared.
  /// \throws InvalidArgument unless T' is finite and > 0
  DescriptorOcpTpl withHorizon(Scalar horizon) const;
  /// \brief The same problem with a terminal cost: J = ∫₀ᵀ r dt + x(T)ᵀ S x(T). With S = P of
  /// the LQR (LqrTpl::p()), the value of the problem without constraints beyond T, a plan over a
  /// short horizon ends where the LQR law takes over (receding-horizon control); E's LU is
  /// shared. withHorizon() keeps it.
  /// \throws InvalidArgument unless S is N × N, finite, symmetric (to 1e-12 relative) and
  /// positive semidefinite
  DescriptorOcpTpl withTerminalCost(MatrixXs s) const;
  /// S of the terminal cost x(T)ᵀ S x(T) (0 × 0: none).
  const MatrixXs& terminalCost() const { return terminal_cost_; }
  bool hasTerminalCost() const { return terminal_cost_.size() > 0; }
  /// \brief The sparse LU of E, factorised when the problem was built (shared by copies).
  const DescriptorLuTpl<Scalar>& eLu() const { return e_lu_; }

  /// Whether the problem has state constraints (and so a penalty).
  bool hasConstraints() const { return penalty_.has_value(); }
  /// \brief The penalty Π of the constraints, at its target sharpness β.
  /// \throws InvalidArgument if the problem has no constraints
  const Penalty& penalty() const;
  /// \brief The state constraints (those of penalty()). \throws InvalidArgument without any
  const Constraints& constraints() const { return penalty().constraints(); }
  /// \brief max_i C_i(x) (≤ 0: every constraint holds); −∞ without constraints.
  Scalar maxConstraint(const Eigen::Ref<const VectorXs>& x) const;
  /// \brief Requires a start that satisfies every constraint. \throws InvalidArgument naming
  /// `name` and the most violated constraint.
  void requireFeasible(const std::string& name, const Eigen::Ref<const VectorXs>& x) const;

 private:
  SparseMatrixXs e_, a_, d_, q_;
  MatrixXs r_;
  Scalar horizon_;
  MatrixXs terminal_cost_;  // S (0 × 0: none)
  std::optional<Penalty> penalty_;
  DescriptorLuTpl<Scalar> e_lu_;
};

}  // namespace kfb

#include "kfb/ocp/descriptor-ocp.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::DescriptorOcpTpl)

#endif  // KFB_OCP_DESCRIPTOR_OCP_HPP_
