// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEEDBACK_FUNCTION_FEEDBACK_LAW_HPP_
#define KFB_FEEDBACK_FUNCTION_FEEDBACK_LAW_HPP_

#include <functional>
#include <string>
#include <utility>

#include <Eigen/Core>

#include "kfb/errors.hpp"
#include "kfb/feedback/feedback-law.hpp"

namespace kfb {

/// \brief A user's own law as a callable `void(const Ref<const VectorXs>& x, Ref<VectorXs> u)`,
/// e.g. a lambda, so that it runs in the closed-loop simulation like the built-in laws. The
/// callable must be thread-safe if the law is shared between threads.
template <typename Scalar_>
class FunctionFeedbackLawTpl : public FeedbackLawTpl<Scalar_> {
 public:
  using Scalar = Scalar_;
  using Base = FeedbackLawTpl<Scalar>;
  using typename Base::VectorXs;
  using typename Base::Workspace;
  using Function = std::function<void(const Eigen::Ref<const VectorXs>& x, Eigen::Ref<VectorXs> u)>;

  FunctionFeedbackLawTpl(Eigen::Index state_dim, Eigen::Index control_dim, Function function)
      : state_dim_(state_dim), control_dim_(control_dim), function_(std::move(function)) {
    if (state_dim < 1 || control_dim < 1)
      throw InvalidArgument("function feedback law: dimensions " + std::to_string(state_dim) +
                            " -> " + std::to_string(control_dim) + " must be >= 1");
    if (!function_) throw InvalidArgument("function feedback law: empty function");
  }
  Eigen::Index stateDim() const override { return state_dim_; }
  Eigen::Index controlDim() const override { return control_dim_; }
  void evaluate(const Eigen::Ref<const VectorXs>& x,
                Eigen::Ref<VectorXs> u,
                Workspace&) const override {
    function_(x, u);
  }

 private:
  Eigen::Index state_dim_, control_dim_;
  Function function_;
};

}  // namespace kfb

#endif  // KFB_FEEDBACK_FUNCTION_FEEDBACK_LAW_HPP_
