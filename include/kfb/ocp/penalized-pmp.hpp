// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_PENALIZED_PMP_HPP_
#define KFB_OCP_PENALIZED_PMP_HPP_

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "kfb/bvp/boundary-conditions.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/macros.hpp"
#include "kfb/ocp/descriptor-ocp.hpp"
#include "kfb/ocp/exponential-penalty.hpp"
#include "kfb/ocp/fwd.hpp"

namespace kfb {

/// \brief The Pontryagin two-point BVP of the penalised OCP (paper eqs. 8–12, docs/benchmark.md
/// §4), written with a mass matrix so that E⁻¹ is never formed.
///
/// H = pᵀE⁻¹(Ax + Du) + xᵀQx + uᵀRu + Π(x). With the scaled costate λ = E⁻ᵀp:
///
///     E x' = A x + D u*,          u* = −½ R⁻¹ Dᵀ λ  (= −½ R⁻¹ Dᵀ E⁻ᵀ p)
///     Eᵀλ' = −Aᵀλ − 2Qx − ∇Π(x)   (= p' = −∇ₓH)
///     x(0) = x0,  λ(T) = 0 (⇔ p(T) = 0; with a terminal cost x(T)ᵀSx(T): Eᵀλ(T) = 2 S x(T))
///
/// so w = [x; λ] solves 𝓜 w' = G(w) with 𝓜 = blkdiag(E, Eᵀ) and the sparse Jacobian
/// ∂G/∂w = [[A, −½DR⁻¹Dᵀ], [−2Q − ∇²Π(x), −Aᵀ]]. The costate p = Eᵀλ is ∇ₓv along the optimal
/// trajectory. Satisfies the Problem concept of CollocationSolver, with the split Jacobian:
/// G₀ = [[A, −½DR⁻¹Dᵀ], [−2Q, −Aᵀ]] is constant and only −∇²Π(x) varies, on the rows λ_c and
/// columns x_c of the constrained state entries c (none without the obstacle).
template <typename Scalar_>
class PenalizedPmpProblemTpl {
 public:
  using Scalar = Scalar_;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using SparseMatrixXs = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;
  using Penalty = ExponentialPenaltyTpl<Scalar>;
  using Conditions = SeparatedBoundaryConditionsTpl<Scalar>;

  /// \param[in] ocp the problem (E, A, D, Q, R and the constraints' penalty)
  /// \param[in] with_obstacle false, or a problem without constraints: the LQ problem without
  /// penalty
  explicit PenalizedPmpProblemTpl(const DescriptorOcpTpl<Scalar>& ocp, bool with_obstacle = true);
  /// \brief The problem of the GST model: that of makeGstOcp(model).
  explicit PenalizedPmpProblemTpl(const GstModelTpl<Scalar>& model, bool with_obstacle = true);

  /// n = 2N
  int dim() const { return 2 * n_; }
  int stateDim() const { return n_; }
  const SparseMatrixXs& massMatrix() const { return mass_; }
  bool withObstacle() const { return with_obstacle_; }
  int controlDim() const { return static_cast<int>(r_.rows()); }
  /// \brief The penalty's β (continuation parameter). \throws InvalidArgument for a β the
  /// constraints refuse (StateConstraintsTpl::requirePenaltySharpness()), or a problem without
  /// constraints.
  void setPenaltyBeta(Scalar beta);
  Scalar penaltyBeta() const { return penalty().beta(); }
  /// \throws InvalidArgument for a problem without constraints
  const Penalty& penalty() const;

  /// \brief G(t, w) (size 2N).
  void rhs(Scalar t, const Eigen::Ref<const VectorXs>& w, Eigen::Ref<VectorXs> g) const;
  /// \brief ∂G/∂w (2N × 2N sparse); the pattern is fixed (penalty blocks always present).
  void jacobian(Scalar t, const Eigen::Ref<const VectorXs>& w, SparseMatrixXs& j) const;
  /// \brief The constant part G₀ of ∂G/∂w (explicit zeros at the penalty blocks).
  const SparseMatrixXs& constantJacobian() const { return jac_template_; }
  /// \brief Rows N + c of the varying block (the λ components of the constrained entries c).
  const std::vector<int>& varyingJacobianRows() const { return varying_rows_; }
  /// \brief Columns c of the varying block (the constrained state entries).
  const std::vector<int>& varyingJacobianCols() const { return varying_cols_; }
  /// \brief The varying block −∇²Π(x) on (rows, cols): the sum of the constraints' k × k
  /// blocks, block diagonal when no two constraints share an entry.
  void varyingJacobian(Scalar t, const Eigen::Ref<const VectorXs>& w, Eigen::Ref<MatrixXs> h) const;

  /// \brief x(0) = x0 on the first N components, λ(T) = 0 on the last N — or, with the
  /// problem's terminal cost, Eᵀλ(T) − 2 S x(T) = 0.
  Conditions boundaryConditions(const VectorXs& x0) const;
  /// \brief u* = −½ R⁻¹ Dᵀ λ (size 2) from w = [x; λ].
  VectorXs control(const Eigen::Ref<const VectorXs>& w) const;
  /// \brief p = Eᵀλ (size N).
  VectorXs costate(const Eigen::Ref<const VectorXs>& w) const;
  /// \brief r_pen(x, u) = xᵀQx + uᵀRu (+ Π(x) with obstacle).
  Scalar runningCost(const Eigen::Ref<const VectorXs>& x,
                     const Eigen::Ref<const VectorXs>& u) const;

 private:
  int n_;
  bool with_obstacle_;
  SparseMatrixXs e_, a_, at_, q_, d_, mass_;
  MatrixXs r_inv_, half_gain_;  // R⁻¹, ½ R⁻¹ Dᵀ (2 × N, dense: two rows)
  MatrixXs r_;
  MatrixXs terminal_cost_;          // S of x(T)ᵀ S x(T) (0 × 0: none)
  std::optional<Penalty> penalty_;  // the constraints' penalty, if the problem has constraints
  SparseMatrixXs jac_template_;     // constant part, explicit zeros at the penalty blocks
  std::vector<int> penalty_slots_;  // value index of each (i, a, b) entry of constraint i's block
  std::vector<int> varying_rows_, varying_cols_;
  std::vector<int> varying_index_;  // position in varying_cols_ of dof(i, a), row by row
};

}  // namespace kfb

#include "kfb/ocp/penalized-pmp.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::PenalizedPmpProblemTpl)

#endif  // KFB_OCP_PENALIZED_PMP_HPP_
