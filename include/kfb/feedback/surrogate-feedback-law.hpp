// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEEDBACK_SURROGATE_FEEDBACK_LAW_HPP_
#define KFB_FEEDBACK_SURROGATE_FEEDBACK_LAW_HPP_

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "kfb/feedback/feedback-law.hpp"
#include "kfb/feedback/fwd.hpp"
#include "kfb/kernels/multi-stage-surrogate.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief The paper's feedback law (eq. 7) with a surrogate s ≈ ∇v:
/// K(x; s) = argmin_u f(x, u)·s(x) + r(x, u) = −½ R⁻¹ Dᵀ E⁻ᵀ s(x).
///
/// The constant map M = −½ R⁻¹ Dᵀ E⁻ᵀ = −½ R⁻¹ B̃ᵀ (m × N, B̃ = E⁻¹D by a sparse LU of E) is
/// folded into the surrogate's coefficients once (α ← α Mᵀ), so one evaluation is, per stage, one
/// kernel column k(C, x) (a GEMV with the centres and n exponentials; z = Lx first for a stage
/// with an input map) and one n × m GEMV — allocation-free with a workspace from makeWorkspace().
template <typename Scalar_>
class SurrogateFeedbackLawTpl : public FeedbackLawTpl<Scalar_> {
 public:
  using Scalar = Scalar_;
  using Base = FeedbackLawTpl<Scalar>;
  using typename Base::MatrixXs;
  using typename Base::VectorXs;
  using typename Base::Workspace;
  using SparseMatrixXs = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;
  using Surrogate = MultiStageSurrogateTpl<Scalar>;

  /// \brief The law of an OCP (its E, D, R) with the surrogate s: R^N → R^N of ∇v.
  SurrogateFeedbackLawTpl(const Surrogate& surrogate, const DescriptorOcpTpl<Scalar>& ocp);
  /// \brief The law of the GST model's OCP (makeGstOcp()).
  SurrogateFeedbackLawTpl(const Surrogate& surrogate, const GstModelTpl<Scalar>& model);
  /// \brief The law for E ẋ = A x + D u with control cost uᵀRu.
  /// \throws InvalidArgument for mismatched sizes, a non-SPD R or a singular E.
  SurrogateFeedbackLawTpl(const Surrogate& surrogate,
                          const SparseMatrixXs& e,
                          const SparseMatrixXs& d,
                          const MatrixXs& r);

  Eigen::Index stateDim() const override { return folded_.inputDim(); }
  Eigen::Index controlDim() const override { return folded_.outputDim(); }
  Workspace makeWorkspace() const override;
  void evaluate(const Eigen::Ref<const VectorXs>& x,
                Eigen::Ref<VectorXs> u,
                Workspace& workspace) const override;
  bool hasJacobian() const override { return true; }
  /// ∂u/∂x = Σ_stages Σⱼ aⱼ ∇ₓk(Lx, cⱼ)ᵀ (aⱼ the folded coefficients, L a stage's input map),
  /// by matrix products.
  bool jacobian(const Eigen::Ref<const VectorXs>& x,
                Eigen::Ref<MatrixXs> du_dx,
                Workspace& workspace) const override;

  /// The map M = −½ R⁻¹ Dᵀ E⁻ᵀ (m × N).
  const MatrixXs& controlMap() const { return control_map_; }
  /// x ↦ M s(x) as a surrogate R^N → R^m (the folded coefficients).
  const Surrogate& foldedSurrogate() const { return folded_; }

 private:
  /// Adds one stage's Σⱼ aⱼ ∇k(x, cⱼ)ᵀ at its kernel input x to du_dx (m × r).
  static void addStageJacobian(const KernelExpansionTpl<Scalar>& stage,
                               const Eigen::Ref<const VectorXs>& x,
                               Eigen::Ref<MatrixXs> du_dx,
                               VectorXs& k,
                               VectorXs& weight,
                               VectorXs& column_sum);

  MatrixXs control_map_;
  Surrogate folded_;
};

}  // namespace kfb

#include "kfb/feedback/surrogate-feedback-law.hxx"

KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::SurrogateFeedbackLawTpl)

#endif  // KFB_FEEDBACK_SURROGATE_FEEDBACK_LAW_HPP_
