// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_KERNELS_MULTI_STAGE_SURROGATE_HPP_
#define KFB_KERNELS_MULTI_STAGE_SURROGATE_HPP_

#include <vector>

#include <Eigen/Core>

#include "kfb/kernels/fwd.hpp"
#include "kfb/kernels/kernel-expansion.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief The surrogate s = s₁ + s₂ + … of the value-function gradient: a sum of kernel
/// expansions, each with its own kernel, γ and centres (paper section 4: a linear stage for the
/// LQR part, then a linear×Gaussian stage fitted to the residual).
///
/// Stage k is fitted to Y − (s₁ + … + s_{k−1})(X); residual() gives exactly that target.
template <typename Scalar_>
class MultiStageSurrogateTpl {
 public:
  using Scalar = Scalar_;
  using Stage = KernelExpansionTpl<Scalar>;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  /// \brief The zero surrogate R^d → R^q (no stages).
  MultiStageSurrogateTpl(Eigen::Index input_dim, Eigen::Index output_dim);

  Eigen::Index inputDim() const { return input_dim_; }
  Eigen::Index outputDim() const { return output_dim_; }
  const std::vector<Stage>& stages() const { return stages_; }
  Eigen::Index numStages() const { return static_cast<Eigen::Index>(stages_.size()); }
  /// Centres summed over the stages.
  Eigen::Index numCenters() const;

  /// \brief Appends a stage. \throws InvalidArgument if its dimensions differ from the surrogate's.
  void addStage(Stage stage);

  /// \brief s(x) (q).
  VectorXs evaluate(const Eigen::Ref<const VectorXs>& x) const;
  /// \brief s at the rows of X (N × d) → N × q.
  MatrixXs evaluateRows(const Eigen::Ref<const MatrixXs>& x) const;
  /// \brief Y − s(X) (N × q): the target of the next stage.
  MatrixXs residual(const Eigen::Ref<const MatrixXs>& x, const Eigen::Ref<const MatrixXs>& y) const;

  /// \brief The surrogate of x ↦ M·s(x) (M is q' × q), stage by stage.
  MultiStageSurrogateTpl transformed(const Eigen::Ref<const MatrixXs>& m) const;

 private:
  Eigen::Index input_dim_, output_dim_;
  std::vector<Stage> stages_;
};

}  // namespace kfb

#include "kfb/kernels/multi-stage-surrogate.hxx"

KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::MultiStageSurrogateTpl)

#endif  // KFB_KERNELS_MULTI_STAGE_SURROGATE_HPP_
