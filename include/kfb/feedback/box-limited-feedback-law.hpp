// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEEDBACK_BOX_LIMITED_FEEDBACK_LAW_HPP_
#define KFB_FEEDBACK_BOX_LIMITED_FEEDBACK_LAW_HPP_

#include <memory>

#include <Eigen/Core>

#include "kfb/feedback/feedback-law.hpp"
#include "kfb/feedback/fwd.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief A law with box limits lower ≤ u ≤ upper: the inner law's u clipped componentwise.
///
/// For a diagonal R this is exact: the Hamiltonian's minimiser over the box of a separable
/// quadratic uᵀRu + bᵀu is the unconstrained minimiser clipped. For a non-diagonal R clipping is
/// only a projection (isExactFor() tells).
template <typename Scalar_>
class BoxLimitedFeedbackLawTpl : public FeedbackLawTpl<Scalar_> {
 public:
  using Scalar = Scalar_;
  using Base = FeedbackLawTpl<Scalar>;
  using typename Base::VectorXs;
  using typename Base::Workspace;

  /// \throws InvalidArgument unless lower ≤ upper componentwise, of size controlDim(), no NaN
  /// (±∞ allowed: an unbounded side).
  BoxLimitedFeedbackLawTpl(std::shared_ptr<const Base> law, VectorXs lower, VectorXs upper);

  Eigen::Index stateDim() const override { return law_->stateDim(); }
  Eigen::Index controlDim() const override { return law_->controlDim(); }
  Workspace makeWorkspace() const override { return law_->makeWorkspace(); }
  void evaluate(const Eigen::Ref<const VectorXs>& x,
                Eigen::Ref<VectorXs> u,
                Workspace& workspace) const override;
  /// The inner law at time t, clipped (so a time-varying inner law keeps its time).
  void evaluateAt(Scalar t,
                  const Eigen::Ref<const VectorXs>& x,
                  Eigen::Ref<VectorXs> u,
                  Workspace& workspace) const override;

  const VectorXs& lower() const { return lower_; }
  const VectorXs& upper() const { return upper_; }
  /// \brief Whether clipping is the exact constrained minimiser for control weight R.
  static bool isExactFor(
      const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>>& r);

 private:
  std::shared_ptr<const Base> law_;
  VectorXs lower_, upper_;
};

}  // namespace kfb

#include "kfb/feedback/box-limited-feedback-law.hxx"

KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::BoxLimitedFeedbackLawTpl)

#endif  // KFB_FEEDBACK_BOX_LIMITED_FEEDBACK_LAW_HPP_
