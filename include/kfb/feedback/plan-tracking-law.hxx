// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEEDBACK_PLAN_TRACKING_LAW_HXX_
#define KFB_FEEDBACK_PLAN_TRACKING_LAW_HXX_

#include <algorithm>
#include <string>
#include <utility>

#include "kfb/errors.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
PlanTrackingLawTpl<Scalar>::PlanTrackingLawTpl(VectorXs t, MatrixXs x, MatrixXs u, MatrixXs gain)
    : t_(std::move(t)), x_(std::move(x)), u_(std::move(u)), gain_(std::move(gain)) {
  const auto k = t_.size();
  if (k == 0) throw InvalidArgument("plan tracking law: the plan's times t are empty");
  if (x_.cols() != k || u_.cols() != k)
    throw InvalidArgument("plan tracking law: x has " + std::to_string(x_.cols()) + " and u has " +
                          std::to_string(u_.cols()) + " columns, expected one per time (" +
                          std::to_string(k) + ")");
  if (gain_.rows() != u_.rows() || gain_.cols() != x_.rows())
    throw InvalidArgument("plan tracking law: the gain is " + std::to_string(gain_.rows()) + " × " +
                          std::to_string(gain_.cols()) + ", expected " + std::to_string(u_.rows()) +
                          " × " + std::to_string(x_.rows()) + " (controls × states)");
  requireAllFinite("plan tracking law: t", t_);
  requireAllFinite("plan tracking law: x", x_);
  requireAllFinite("plan tracking law: u", u_);
  requireAllFinite("plan tracking law: gain", gain_);
  for (Eigen::Index i = 1; i < k; ++i)
    if (!(t_(i) > t_(i - 1)))
      throw InvalidArgument("plan tracking law: the times t must increase strictly (t[" +
                            std::to_string(i) + "] = " + std::to_string(t_(i)) + " after " +
                            std::to_string(t_(i - 1)) + ")");
}

template <typename Scalar>
typename PlanTrackingLawTpl<Scalar>::Workspace PlanTrackingLawTpl<Scalar>::makeWorkspace() const {
  Workspace workspace;
  workspace.buffers = {VectorXs(x_.rows()), VectorXs(u_.rows())};
  return workspace;
}

template <typename Scalar>
void PlanTrackingLawTpl<Scalar>::evaluate(const Eigen::Ref<const VectorXs>& x,
                                          Eigen::Ref<VectorXs> u,
                                          Workspace& workspace) const {
  evaluateAt(t_(0), x, u, workspace);
}

template <typename Scalar>
void PlanTrackingLawTpl<Scalar>::locate(Scalar t, Eigen::Index& i, Scalar& w) const {
  const Eigen::Index last = t_.size() - 1;
  i = std::clamp<Eigen::Index>(
      std::upper_bound(t_.data(), t_.data() + t_.size(), t) - t_.data() - 1, 0,
      std::max<Eigen::Index>(last - 1, 0));
  const Eigen::Index j = std::min(i + 1, last);
  w = j == i ? Scalar(0) : std::clamp((t - t_(i)) / (t_(j) - t_(i)), Scalar(0), Scalar(1));
}

template <typename Scalar>
void PlanTrackingLawTpl<Scalar>::evaluateAt(Scalar t,
                                            const Eigen::Ref<const VectorXs>& x,
                                            Eigen::Ref<VectorXs> u,
                                            Workspace& workspace) const {
  VectorXs& deviation = workspace.buffers[0];
  VectorXs& correction = workspace.buffers[1];
  Eigen::Index i;
  Scalar w;
  locate(t, i, w);
  const Eigen::Index j = std::min<Eigen::Index>(i + 1, t_.size() - 1);
  deviation = x - (1 - w) * x_.col(i) - w * x_.col(j);
  correction.noalias() = gain_ * deviation;
  u = (1 - w) * u_.col(i) + w * u_.col(j) - correction;
}

template <typename Scalar>
typename PlanTrackingLawTpl<Scalar>::VectorXs PlanTrackingLawTpl<Scalar>::stateAt(Scalar t) const {
  Eigen::Index i;
  Scalar w;
  locate(t, i, w);
  const Eigen::Index j = std::min<Eigen::Index>(i + 1, t_.size() - 1);
  return (1 - w) * x_.col(i) + w * x_.col(j);
}

template <typename Scalar>
bool PlanTrackingLawTpl<Scalar>::jacobian(const Eigen::Ref<const VectorXs>&,
                                          Eigen::Ref<MatrixXs> du_dx,
                                          Workspace&) const {
  du_dx = -gain_;
  return true;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_FEEDBACK_PLAN_TRACKING_LAW_HXX_
