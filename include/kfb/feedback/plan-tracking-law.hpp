// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEEDBACK_PLAN_TRACKING_LAW_HPP_
#define KFB_FEEDBACK_PLAN_TRACKING_LAW_HPP_

#include <Eigen/Core>

#include "kfb/feedback/feedback-law.hpp"
#include "kfb/feedback/fwd.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief A time-varying law that follows a plan (x*(t), u*(t)), say an open-loop optimum:
/// u = u*(t) − G (x − x*(t)), the plan's control plus a stabilising gain on the deviation.
///
/// x* and u* are interpolated linearly between the plan's grid points and held constant outside
/// its time span. On the nominal plant and from the plan's start the deviation stays at the
/// interpolation error, so the loop reproduces the plan; G (an LQR gain, say) corrects what a
/// disturbance or the interpolation adds. evaluate() without a time is the law at the plan's
/// first time; the closed-loop simulator calls evaluateAt() with its own.
template <typename Scalar_>
class PlanTrackingLawTpl : public FeedbackLawTpl<Scalar_> {
 public:
  using Scalar = Scalar_;
  using Base = FeedbackLawTpl<Scalar>;
  using typename Base::MatrixXs;
  using typename Base::VectorXs;
  using typename Base::Workspace;

  /// \param[in] t the plan's times (K ≥ 1, finite, strictly increasing)
  /// \param[in] x its states (N × K)  \param[in] u its controls (m × K)
  /// \param[in] gain G (m × N), finite
  /// \throws InvalidArgument naming the argument whose size or entries do not fit
  PlanTrackingLawTpl(VectorXs t, MatrixXs x, MatrixXs u, MatrixXs gain);

  Eigen::Index stateDim() const override { return x_.rows(); }
  Eigen::Index controlDim() const override { return u_.rows(); }
  Workspace makeWorkspace() const override;
  void evaluate(const Eigen::Ref<const VectorXs>& x,
                Eigen::Ref<VectorXs> u,
                Workspace& workspace) const override;
  void evaluateAt(Scalar t,
                  const Eigen::Ref<const VectorXs>& x,
                  Eigen::Ref<VectorXs> u,
                  Workspace& workspace) const override;
  bool hasJacobian() const override { return true; }
  /// ∂u/∂x = −G (at every time).
  bool jacobian(const Eigen::Ref<const VectorXs>& x,
                Eigen::Ref<MatrixXs> du_dx,
                Workspace& workspace) const override;

  /// \brief x*(t), interpolated as evaluateAt() does (allocates: for monitoring, not the loop).
  VectorXs stateAt(Scalar t) const;
  const VectorXs& times() const { return t_; }
  const MatrixXs& gain() const { return gain_; }

 private:
  /// The interval i of t (t_i ≤ t ≤ t_{i+1}, clamped to the span) and the weight w of t_{i+1}.
  void locate(Scalar t, Eigen::Index& i, Scalar& w) const;

  VectorXs t_;
  MatrixXs x_, u_, gain_;
};

}  // namespace kfb

#include "kfb/feedback/plan-tracking-law.hxx"

KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::PlanTrackingLawTpl)

#endif  // KFB_FEEDBACK_PLAN_TRACKING_LAW_HPP_
