// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEEDBACK_PROJECTED_FEEDBACK_LAW_HPP_
#define KFB_FEEDBACK_PROJECTED_FEEDBACK_LAW_HPP_

#include <Eigen/Core>

#include "kfb/feedback/feedback-law.hpp"
#include "kfb/feedback/fwd.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief A law of a reduced model acting on the full-order plant: the measured full state x is
/// projected, z = W x, and the reduced law gives u = K_r(z) — how a controller designed on a
/// reduced model closes the loop around the plant it reduces. W = diag(P, …, P), the same block
/// on each of `copies` equal parts of x: for a second-order model reduced by q ≈ T q_r, the state
/// [q; q̇] takes P = CraigBamptonReductionTpl::projector() twice, at half the cost of the dense W.
/// Allocation-free like the law it wraps; ∂u/∂x = ∂K_r/∂z · W when that law has a Jacobian.
template <typename Scalar_>
class ProjectedFeedbackLawTpl : public FeedbackLawTpl<Scalar_> {
 public:
  using Scalar = Scalar_;
  using Base = FeedbackLawTpl<Scalar>;
  using typename Base::MatrixXs;
  using typename Base::VectorXs;
  using typename Base::Workspace;

  /// \param[in] reduced_law the law on z (kept by reference: it must outlive this law)
  /// \param[in] block P (finite; `copies` · its rows = reduced_law.stateDim())
  /// \param[in] copies how many times P repeats on the diagonal of W (≥ 1)
  /// \throws InvalidArgument if the sizes do not match the law's state or P is not finite
  ProjectedFeedbackLawTpl(const Base& reduced_law, MatrixXs block, int copies = 1);

  Eigen::Index stateDim() const override { return copies_ * block_.cols(); }
  Eigen::Index controlDim() const override { return law_.controlDim(); }
  /// The reduced law's workspace and one buffer for z (last).
  Workspace makeWorkspace() const override;
  void evaluate(const Eigen::Ref<const VectorXs>& x,
                Eigen::Ref<VectorXs> u,
                Workspace& workspace) const override;
  /// u = K_r(t, W x): a time-varying reduced law (a plan's tracking) keeps its time.
  void evaluateAt(Scalar t,
                  const Eigen::Ref<const VectorXs>& x,
                  Eigen::Ref<VectorXs> u,
                  Workspace& workspace) const override;
  bool hasJacobian() const override { return law_.hasJacobian(); }
  /// ∂u/∂x = ∂K_r/∂z(Wx) · W (allocates the m × r factor).
  bool jacobian(const Eigen::Ref<const VectorXs>& x,
                Eigen::Ref<MatrixXs> du_dx,
                Workspace& workspace) const override;
  /// P, the block of W.
  const MatrixXs& block() const { return block_; }

 private:
  /// z = W x, block by block.
  void project(const Eigen::Ref<const VectorXs>& x, VectorXs& z) const;

  const Base& law_;
  MatrixXs block_;
  int copies_;
};

}  // namespace kfb

#include "kfb/feedback/projected-feedback-law.hxx"

KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::ProjectedFeedbackLawTpl)

#endif  // KFB_FEEDBACK_PROJECTED_FEEDBACK_LAW_HPP_
