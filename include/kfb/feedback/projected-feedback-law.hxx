// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEEDBACK_PROJECTED_FEEDBACK_LAW_HXX_
#define KFB_FEEDBACK_PROJECTED_FEEDBACK_LAW_HXX_

#include <string>
#include <utility>

#include "kfb/errors.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {
namespace internal {

// Takes the last buffer (z) out of the workspace while the reduced law runs on the rest — it
// may use buffers.back() itself — and puts it back, also when that law throws. Moving an Eigen
// vector and pop/push within the capacity allocate nothing.
template <typename Scalar>
class BorrowedLastBuffer {
 public:
  explicit BorrowedLastBuffer(FeedbackWorkspaceTpl<Scalar>& w)
      : w_(w), v_(std::move(w.buffers.back())) {
    w_.buffers.pop_back();
  }
  ~BorrowedLastBuffer() { w_.buffers.push_back(std::move(v_)); }
  BorrowedLastBuffer(const BorrowedLastBuffer&) = delete;
  BorrowedLastBuffer& operator=(const BorrowedLastBuffer&) = delete;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& get() { return v_; }

 private:
  FeedbackWorkspaceTpl<Scalar>& w_;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> v_;
};

}  // namespace internal

template <typename Scalar>
ProjectedFeedbackLawTpl<Scalar>::ProjectedFeedbackLawTpl(const Base& reduced_law,
                                                         MatrixXs block,
                                                         int copies)
    : law_(reduced_law), block_(std::move(block)), copies_(copies) {
  if (copies < 1)
    internal::throwOutOfRange("projected feedback law: copies", copies, "an integer >= 1");
  if (copies_ * block_.rows() != law_.stateDim())
    throw InvalidArgument("projected feedback law: " + std::to_string(copies_) + " x " +
                          std::to_string(block_.rows()) + " projected entries, the reduced law's " +
                          "state has " + std::to_string(law_.stateDim()));
  requireAllFinite("projected feedback law: projector", block_);
}

template <typename Scalar>
typename ProjectedFeedbackLawTpl<Scalar>::Workspace ProjectedFeedbackLawTpl<Scalar>::makeWorkspace()
    const {
  Workspace w = law_.makeWorkspace();
  w.buffers.emplace_back(law_.stateDim());
  return w;
}

template <typename Scalar>
void ProjectedFeedbackLawTpl<Scalar>::project(const Eigen::Ref<const VectorXs>& x,
                                              VectorXs& z) const {
  const Eigen::Index rows = block_.rows(), cols = block_.cols();
  for (int c = 0; c < copies_; ++c)
    z.segment(c * rows, rows).noalias() = block_ * x.segment(c * cols, cols);
}

template <typename Scalar>
void ProjectedFeedbackLawTpl<Scalar>::evaluate(const Eigen::Ref<const VectorXs>& x,
                                               Eigen::Ref<VectorXs> u,
                                               Workspace& workspace) const {
  internal::BorrowedLastBuffer<Scalar> z(workspace);
  project(x, z.get());
  law_.evaluate(z.get(), u, workspace);
}

template <typename Scalar>
void ProjectedFeedbackLawTpl<Scalar>::evaluateAt(Scalar t,
                                                 const Eigen::Ref<const VectorXs>& x,
                                                 Eigen::Ref<VectorXs> u,
                                                 Workspace& workspace) const {
  internal::BorrowedLastBuffer<Scalar> z(workspace);
  project(x, z.get());
  law_.evaluateAt(t, z.get(), u, workspace);
}

template <typename Scalar>
bool ProjectedFeedbackLawTpl<Scalar>::jacobian(const Eigen::Ref<const VectorXs>& x,
                                               Eigen::Ref<MatrixXs> du_dx,
                                               Workspace& workspace) const {
  internal::BorrowedLastBuffer<Scalar> z(workspace);
  project(x, z.get());
  MatrixXs du_dz(law_.controlDim(), law_.stateDim());
  if (!law_.jacobian(z.get(), du_dz, workspace)) return false;
  const Eigen::Index rows = block_.rows(), cols = block_.cols();
  for (int c = 0; c < copies_; ++c)
    du_dx.middleCols(c * cols, cols).noalias() = du_dz.middleCols(c * rows, rows) * block_;
  return true;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_FEEDBACK_PROJECTED_FEEDBACK_LAW_HXX_
