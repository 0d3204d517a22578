// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEEDBACK_LQR_FEEDBACK_LAW_HPP_
#define KFB_FEEDBACK_LQR_FEEDBACK_LAW_HPP_

#include <Eigen/Core>

#include "kfb/feedback/feedback-law.hpp"
#include "kfb/feedback/fwd.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief The linear law u = −G x; for the LQR G = R⁻¹B̃ᵀP (the exact optimal feedback of the
/// obstacle-free problem, the baseline of every comparison).
template <typename Scalar_>
class LqrFeedbackLawTpl : public FeedbackLawTpl<Scalar_> {
 public:
  using Scalar = Scalar_;
  using Base = FeedbackLawTpl<Scalar>;
  using typename Base::MatrixXs;
  using typename Base::VectorXs;
  using typename Base::Workspace;

  /// \brief The LQR law of `lqr` (G = lqr.gain()).
  explicit LqrFeedbackLawTpl(const LqrTpl<Scalar>& lqr);
  /// \brief u = −G x for a given gain G (m × N, finite).
  explicit LqrFeedbackLawTpl(MatrixXs gain);

  Eigen::Index stateDim() const override { return gain_.cols(); }
  Eigen::Index controlDim() const override { return gain_.rows(); }
  void evaluate(const Eigen::Ref<const VectorXs>& x,
                Eigen::Ref<VectorXs> u,
                Workspace& workspace) const override;
  bool hasJacobian() const override { return true; }
  /// ∂u/∂x = −G.
  bool jacobian(const Eigen::Ref<const VectorXs>& x,
                Eigen::Ref<MatrixXs> du_dx,
                Workspace& workspace) const override;
  const MatrixXs& gain() const { return gain_; }

 private:
  MatrixXs gain_;
};

}  // namespace kfb

#include "kfb/feedback/lqr-feedback-law.hxx"

KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::LqrFeedbackLawTpl)

#endif  // KFB_FEEDBACK_LQR_FEEDBACK_LAW_HPP_
