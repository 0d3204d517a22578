// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEEDBACK_SURROGATE_FEEDBACK_LAW_HXX_
#define KFB_FEEDBACK_SURROGATE_FEEDBACK_LAW_HXX_

#include <string>

#include <Eigen/Cholesky>

#include <cmath>

#include "kfb/errors.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {
namespace internal {

/// M = −½ R⁻¹ (E⁻¹ D)ᵀ, with E factorised sparse (e_lu).
template <typename Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> surrogateControlMap(
    const DescriptorLuTpl<Scalar>& e_lu,
    const Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>& d,
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& r) {
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  if (d.rows() != e_lu.size() || r.rows() != d.cols() || r.cols() != d.cols())
    throw InvalidArgument("surrogate feedback law: E is " + std::to_string(e_lu.size()) + " x " +
                          std::to_string(e_lu.size()) + ", D " + std::to_string(d.rows()) + " x " +
                          std::to_string(d.cols()) + ", R " + std::to_string(r.rows()) + " x " +
                          std::to_string(r.cols()) + "; expected N x N, N x m, m x m");
  requireAllFinite("surrogate feedback law: R", r);
  const Eigen::LLT<MatrixXs> r_llt(r);
  if (r_llt.info() != Eigen::Success ||
      (r - r.transpose()).cwiseAbs().maxCoeff() > Scalar(1e-12) * r.cwiseAbs().maxCoeff())
    throw InvalidArgument("surrogate feedback law: R must be symmetric positive definite");
  const MatrixXs b_tilde = e_lu.solve(MatrixXs(d));
  return Scalar(-0.5) * r_llt.solve(b_tilde.transpose());
}

/// x ↦ M s(x), after checking that s maps R^N → R^N.
template <typename Scalar>
MultiStageSurrogateTpl<Scalar> foldSurrogate(
    const MultiStageSurrogateTpl<Scalar>& surrogate,
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& control_map) {
  const Eigen::Index n = control_map.cols();
  if (surrogate.inputDim() != n || surrogate.outputDim() != n)
    throw InvalidArgument("surrogate feedback law: the surrogate maps R^" +
                          std::to_string(surrogate.inputDim()) + " -> R^" +
                          std::to_string(surrogate.outputDim()) +
                          ", expected R^N -> R^N with N = " + std::to_string(n));
  return surrogate.transformed(control_map);
}

}  // namespace internal

template <typename Scalar>
SurrogateFeedbackLawTpl<Scalar>::SurrogateFeedbackLawTpl(const Surrogate& surrogate,
                                                         const DescriptorOcpTpl<Scalar>& ocp)
    : control_map_(internal::surrogateControlMap(ocp.eLu(), ocp.D(), ocp.R())),
      folded_(internal::foldSurrogate(surrogate, control_map_)) {}

template <typename Scalar>
SurrogateFeedbackLawTpl<Scalar>::SurrogateFeedbackLawTpl(const Surrogate& surrogate,
                                                         const GstModelTpl<Scalar>& model)
    : SurrogateFeedbackLawTpl(surrogate, makeGstOcp(model)) {}

template <typename Scalar>
SurrogateFeedbackLawTpl<Scalar>::SurrogateFeedbackLawTpl(const Surrogate& surrogate,
                                                         const SparseMatrixXs& e,
                                                         const SparseMatrixXs& d,
                                                         const MatrixXs& r)
    : control_map_(internal::surrogateControlMap(
          DescriptorLuTpl<Scalar>(e, "surrogate feedback law"), d, r)),
      folded_(internal::foldSurrogate(surrogate, control_map_)) {}

template <typename Scalar>
typename SurrogateFeedbackLawTpl<Scalar>::Workspace SurrogateFeedbackLawTpl<Scalar>::makeWorkspace()
    const {
  Workspace workspace;
  // Per stage: the kernel column, for jacobian() the inner products and weighted values, and for
  // a stage with an input map z = Lx and ∂u/∂z (m × r, column-major).
  for (const auto& stage : folded_.stages()) {
    workspace.buffers.emplace_back(stage.numCenters());
    workspace.buffers.emplace_back(stage.numCenters());
    workspace.buffers.emplace_back(stage.hasInputMap() ? stage.centerDim() : 0);
    workspace.buffers.emplace_back(stage.hasInputMap() ? stage.outputDim() * stage.centerDim() : 0);
  }
  workspace.buffers.emplace_back(folded_.outputDim());
  return workspace;
}

template <typename Scalar>
void SurrogateFeedbackLawTpl<Scalar>::evaluate(const Eigen::Ref<const VectorXs>& x,
                                               Eigen::Ref<VectorXs> u,
                                               Workspace& workspace) const {
  u.setZero();
  for (std::size_t i = 0; i < folded_.stages().size(); ++i) {
    const auto& stage = folded_.stages()[i];
    if (stage.numCenters() == 0) continue;
    VectorXs& k = workspace.buffers[4 * i];
    if (stage.hasInputMap()) {
      VectorXs& z = workspace.buffers[4 * i + 2];
      stage.mapInput(x, z);
      stage.kernel().column(stage.centers(), stage.centerSquaredNorms(), z, k);
    } else {
      stage.kernel().column(stage.centers(), stage.centerSquaredNorms(), x, k);
    }
    u.noalias() += stage.coefficients().transpose() * k;
  }
}

template <typename Scalar>
bool SurrogateFeedbackLawTpl<Scalar>::jacobian(const Eigen::Ref<const VectorXs>& x,
                                               Eigen::Ref<MatrixXs> du_dx,
                                               Workspace& workspace) const {
  du_dx.setZero();
  for (std::size_t i = 0; i < folded_.stages().size(); ++i) {
    const auto& stage = folded_.stages()[i];
    if (stage.numCenters() == 0) continue;
    VectorXs* buffers = &workspace.buffers[4 * i];
    if (!stage.hasInputMap()) {
      addStageJacobian(stage, x, du_dx, buffers[0], buffers[1], workspace.buffers.back());
      continue;
    }
    // Chain rule: ∂u/∂x = ∂u/∂z · L.
    stage.mapInput(x, buffers[2]);
    Eigen::Map<MatrixXs> du_dz(buffers[3].data(), stage.outputDim(), stage.centerDim());
    du_dz.setZero();
    addStageJacobian(stage, buffers[2], du_dz, buffers[0], buffers[1], workspace.buffers.back());
    du_dx.noalias() += du_dz * stage.inputMap();
  }
  return true;
}

template <typename Scalar>
void SurrogateFeedbackLawTpl<Scalar>::addStageJacobian(const KernelExpansionTpl<Scalar>& stage,
                                                       const Eigen::Ref<const VectorXs>& x,
                                                       Eigen::Ref<MatrixXs> du_dx,
                                                       VectorXs& k,
                                                       VectorXs& weight,
                                                       VectorXs& column_sum) {
  // With kⱼ = ⟨x, cⱼ⟩^a·gⱼ, gⱼ = exp(−γ‖x − cⱼ‖²) (a = 1 for lingauss, 0 for gauss) and
  // ∇kⱼ = a·gⱼ cⱼ − 2γ kⱼ (x − cⱼ):
  //   Σⱼ aⱼ∇kⱼᵀ = A_gᵀ C − 2γ (A_kᵀ 1) xᵀ + 2γ A_kᵀ C,  A_g = diag(a·g) A, A_k = diag(k) A.
  const auto& c = stage.centers();
  const auto& alpha = stage.coefficients();
  const KernelType type = stage.kernel().type();
  if (type == KernelType::kLinear) {  // ∇kⱼ = cⱼ
    du_dx.noalias() += alpha.transpose() * c;
    return;
  }
  const Scalar gamma = stage.kernel().gamma();
  stage.kernel().column(c, stage.centerSquaredNorms(), x, k);  // kⱼ
  if (type == KernelType::kLinearGaussian) {
    weight.noalias() = c * x;  // ⟨x, cⱼ⟩
    // gⱼ = kⱼ/⟨x, cⱼ⟩, computed directly where the inner product vanishes.
    for (Eigen::Index j = 0; j < k.size(); ++j) {
      using std::exp;
      weight(j) = weight(j) != Scalar(0) ? k(j) / weight(j)
                                         : exp(-gamma * (x - c.row(j).transpose()).squaredNorm());
    }
    du_dx.noalias() += (alpha.array().colwise() * weight.array()).matrix().transpose() * c;
  }
  // The Gaussian factor's part, for both types: −2γ Σⱼ aⱼ kⱼ (x − cⱼ)ᵀ.
  const auto weighted = (alpha.array().colwise() * k.array()).matrix();
  column_sum.noalias() = weighted.transpose() * VectorXs::Ones(k.size());
  du_dx.noalias() -= Scalar(2) * gamma * column_sum * x.transpose();
  du_dx.noalias() += Scalar(2) * gamma * weighted.transpose() * c;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_FEEDBACK_SURROGATE_FEEDBACK_LAW_HXX_
