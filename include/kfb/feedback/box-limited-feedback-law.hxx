// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEEDBACK_BOX_LIMITED_FEEDBACK_LAW_HXX_
#define KFB_FEEDBACK_BOX_LIMITED_FEEDBACK_LAW_HXX_

#include <string>
#include <utility>

#include "kfb/errors.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
BoxLimitedFeedbackLawTpl<Scalar>::BoxLimitedFeedbackLawTpl(std::shared_ptr<const Base> law,
                                                           VectorXs lower,
                                                           VectorXs upper)
    : law_(std::move(law)), lower_(std::move(lower)), upper_(std::move(upper)) {
  if (!law_) throw InvalidArgument("box-limited feedback law: no inner law");
  requireSize("box-limited feedback law: lower", lower_, law_->controlDim());
  requireSize("box-limited feedback law: upper", upper_, law_->controlDim());
  for (Eigen::Index i = 0; i < lower_.size(); ++i)
    if (!(lower_(i) <= upper_(i)))  // also false for NaN
      throw InvalidArgument("box-limited feedback law: lower[" + std::to_string(i) +
                            "] = " + internal::formatValue(lower_(i)) + " must be <= upper[" +
                            std::to_string(i) + "] = " + internal::formatValue(upper_(i)));
}

template <typename Scalar>
void BoxLimitedFeedbackLawTpl<Scalar>::evaluate(const Eigen::Ref<const VectorXs>& x,
                                                Eigen::Ref<VectorXs> u,
                                                Workspace& workspace) const {
  law_->evaluate(x, u, workspace);
  u = u.cwiseMax(lower_).cwiseMin(upper_);
}

template <typename Scalar>
void BoxLimitedFeedbackLawTpl<Scalar>::evaluateAt(Scalar t,
                                                  const Eigen::Ref<const VectorXs>& x,
                                                  Eigen::Ref<VectorXs> u,
                                                  Workspace& workspace) const {
  law_->evaluateAt(t, x, u, workspace);
  u = u.cwiseMax(lower_).cwiseMin(upper_);
}

template <typename Scalar>
bool BoxLimitedFeedbackLawTpl<Scalar>::isExactFor(
    const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>>& r) {
  return r.isDiagonal(Scalar(0));
}

}  // namespace kfb
/// \endcond

#endif  // KFB_FEEDBACK_BOX_LIMITED_FEEDBACK_LAW_HXX_
