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
/// reduced model (CraigBamptonReductionTpl::stateProjector()) closes the loop around the plant
/// it reduces. Allocation-free like the law it wraps; ∂u/∂x = ∂K_r/∂z · W when that law has a
/// Jacobian.
template <typename Scalar_>
class ProjectedFeedbackLawTpl : public FeedbackLawTpl<Scalar_> {
 public:
  using Scalar = Scalar_;
  using Base = FeedbackLawTpl<Scalar>;
  using typename Base::MatrixXs;
  using typename Base::VectorXs;
  using typename Base::Workspace;

  /// \param[in] reduced_law the law on z (kept by reference: it must outlive this law)
  /// \param[in] projector W (reduced_law.stateDim() × N, finite)
  /// \throws InvalidArgument if W's rows do not match the law's state or W is not finite
  ProjectedFeedbackLawTpl(const Base& reduced_law, MatrixXs projector);

  Eigen::Index stateDim() const override { return projector_.cols(); }
  Eigen::Index controlDim() const override { return law_.controlDim(); }
  /// The reduced law's workspace and one buffer for z (last).
  Workspace makeWorkspace() const override;
  void evaluate(const Eigen::Ref<const VectorXs>& x,
                Eigen::Ref<VectorXs> u,
                Workspace& workspace) const override;
  bool hasJacobian() const override { return law_.hasJacobian(); }
  /// ∂u/∂x = ∂K_r/∂z(Wx) · W (allocates the m × r factor).
  bool jacobian(const Eigen::Ref<const VectorXs>& x,
                Eigen::Ref<MatrixXs> du_dx,
                Workspace& workspace) const override;
  const MatrixXs& projector() const { return projector_; }

 private:
  const Base& law_;
  MatrixXs projector_;
};

}  // namespace kfb

#include "kfb/feedback/projected-feedback-law.hxx"

KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::ProjectedFeedbackLawTpl)

#endif  // KFB_FEEDBACK_PROJECTED_FEEDBACK_LAW_HPP_
