// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEEDBACK_LQR_FEEDBACK_LAW_HXX_
#define KFB_FEEDBACK_LQR_FEEDBACK_LAW_HXX_

#include <utility>

#include "kfb/errors.hpp"
#include "kfb/ocp/lqr.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
LqrFeedbackLawTpl<Scalar>::LqrFeedbackLawTpl(const LqrTpl<Scalar>& lqr) : gain_(lqr.gain()) {}

template <typename Scalar>
LqrFeedbackLawTpl<Scalar>::LqrFeedbackLawTpl(MatrixXs gain) : gain_(std::move(gain)) {
  if (gain_.size() == 0) throw InvalidArgument("LQR feedback law: the gain is empty");
  requireAllFinite("LQR feedback law: gain", gain_);
}

template <typename Scalar>
void LqrFeedbackLawTpl<Scalar>::evaluate(const Eigen::Ref<const VectorXs>& x,
                                         Eigen::Ref<VectorXs> u,
                                         Workspace&) const {
  u.noalias() = gain_ * x;  // then negate in place: −(G x) as one expression may allocate
  u = -u;
}

template <typename Scalar>
bool LqrFeedbackLawTpl<Scalar>::jacobian(const Eigen::Ref<const VectorXs>&,
                                         Eigen::Ref<MatrixXs> du_dx,
                                         Workspace&) const {
  du_dx = -gain_;
  return true;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_FEEDBACK_LQR_FEEDBACK_LAW_HXX_
