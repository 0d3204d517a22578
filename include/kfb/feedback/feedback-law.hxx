// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEEDBACK_FEEDBACK_LAW_HXX_
#define KFB_FEEDBACK_FEEDBACK_LAW_HXX_

#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
typename FeedbackLawTpl<Scalar>::VectorXs FeedbackLawTpl<Scalar>::control(
    const Eigen::Ref<const VectorXs>& x) const {
  requireSize("feedback law: x", x, stateDim());
  requireAllFinite("feedback law: x", x);
  Workspace workspace = makeWorkspace();
  VectorXs u(controlDim());
  evaluate(x, u, workspace);
  return u;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_FEEDBACK_FEEDBACK_LAW_HXX_
