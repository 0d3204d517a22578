// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEEDBACK_FEEDBACK_LAW_HPP_
#define KFB_FEEDBACK_FEEDBACK_LAW_HPP_

#include <vector>

#include <Eigen/Core>

#include "kfb/feedback/fwd.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief Scratch memory of one caller of a feedback law: create it once with
/// FeedbackLawTpl::makeWorkspace() and pass it to every evaluate() of that caller (thread).
template <typename Scalar>
struct FeedbackWorkspaceTpl {
  std::vector<Eigen::Matrix<Scalar, Eigen::Dynamic, 1>> buffers;
};

/// \brief A state feedback u = K(x) ∈ R^m for x ∈ R^N — the interface the closed-loop
/// simulation and a user's own control loop call.
///
/// Implementations: LqrFeedbackLawTpl (u = −R⁻¹B̃ᵀP x), SurrogateFeedbackLawTpl (the paper's law
/// with a kernel surrogate of ∇v), FunctionFeedbackLawTpl (a user callable), and the decorator
/// BoxLimitedFeedbackLawTpl. evaluate() is const, allocation-free and thread-safe as long as each
/// thread uses its own workspace.
template <typename Scalar_>
class FeedbackLawTpl {
 public:
  using Scalar = Scalar_;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Workspace = FeedbackWorkspaceTpl<Scalar>;

  virtual ~FeedbackLawTpl() = default;

  virtual Eigen::Index stateDim() const = 0;
  virtual Eigen::Index controlDim() const = 0;
  /// \brief The scratch memory evaluate() needs (allocates; call once per caller).
  virtual Workspace makeWorkspace() const { return {}; }
  /// \brief u = K(x). \param[in] x (stateDim()) \param[out] u (controlDim())
  /// \param[in,out] workspace scratch from makeWorkspace()
  /// Sizes are the caller's responsibility here (no checks on the hot path); use control()
  /// for a checked, allocating call.
  virtual void evaluate(const Eigen::Ref<const VectorXs>& x,
                        Eigen::Ref<VectorXs> u,
                        Workspace& workspace) const = 0;

  /// \brief u = K(t, x) for a law that also depends on time, such as PlanTrackingLawTpl (t is
  /// the time of the loop: the closed-loop simulator passes its own). The default is a state
  /// feedback and ignores t: evaluate(x).
  virtual void evaluateAt(Scalar t,
                          const Eigen::Ref<const VectorXs>& x,
                          Eigen::Ref<VectorXs> u,
                          Workspace& workspace) const {
    (void)t;
    evaluate(x, u, workspace);
  }

  /// \brief Whether jacobian() gives ∂K/∂x. The closed-loop integrator asks once per simulation
  /// and then uses it in its Newton iteration instead of N difference quotients. A law that
  /// implements jacobian() says so here (the default: no).
  virtual bool hasJacobian() const { return false; }
  /// \brief The Jacobian ∂K/∂x (m × N) at x, if the law knows it (hasJacobian()); the default
  /// returns false (not available).
  virtual bool jacobian(const Eigen::Ref<const VectorXs>& x,
                        Eigen::Ref<MatrixXs> du_dx,
                        Workspace& workspace) const {
    (void)x, (void)du_dx, (void)workspace;
    return false;
  }

  /// \brief Checked, allocating convenience: K(x). \throws InvalidArgument for a wrong size.
  VectorXs control(const Eigen::Ref<const VectorXs>& x) const;
};

}  // namespace kfb

#include "kfb/feedback/feedback-law.hxx"

KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::FeedbackLawTpl)

#endif  // KFB_FEEDBACK_FEEDBACK_LAW_HPP_
