// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_KERNELS_MULTI_STAGE_SURROGATE_HXX_
#define KFB_KERNELS_MULTI_STAGE_SURROGATE_HXX_

#include <string>
#include <utility>

#include "kfb/errors.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
MultiStageSurrogateTpl<Scalar>::MultiStageSurrogateTpl(Eigen::Index input_dim,
                                                       Eigen::Index output_dim)
    : input_dim_(input_dim), output_dim_(output_dim) {
  if (input_dim < 1) internal::throwOutOfRange("input_dim", input_dim, "an integer >= 1");
  if (output_dim < 1) internal::throwOutOfRange("output_dim", output_dim, "an integer >= 1");
}

template <typename Scalar>
Eigen::Index MultiStageSurrogateTpl<Scalar>::numCenters() const {
  Eigen::Index n = 0;
  for (const auto& stage : stages_) n += stage.numCenters();
  return n;
}

template <typename Scalar>
void MultiStageSurrogateTpl<Scalar>::addStage(Stage stage) {
  if (stage.inputDim() != input_dim_ || stage.outputDim() != output_dim_)
    throw InvalidArgument("surrogate: a stage R^" + std::to_string(stage.inputDim()) + " -> R^" +
                          std::to_string(stage.outputDim()) + " does not fit a surrogate R^" +
                          std::to_string(input_dim_) + " -> R^" + std::to_string(output_dim_));
  stages_.push_back(std::move(stage));
}

template <typename Scalar>
typename MultiStageSurrogateTpl<Scalar>::VectorXs MultiStageSurrogateTpl<Scalar>::evaluate(
    const Eigen::Ref<const VectorXs>& x) const {
  requireSize("surrogate: x", x, input_dim_);
  VectorXs s = VectorXs::Zero(output_dim_);
  for (const auto& stage : stages_) s += stage.evaluate(x);
  return s;
}

template <typename Scalar>
typename MultiStageSurrogateTpl<Scalar>::MatrixXs MultiStageSurrogateTpl<Scalar>::evaluateRows(
    const Eigen::Ref<const MatrixXs>& x) const {
  if (x.cols() != input_dim_)
    throw InvalidArgument("surrogate: points of dimension " + std::to_string(x.cols()) +
                          ", expected " + std::to_string(input_dim_));
  MatrixXs s = MatrixXs::Zero(x.rows(), output_dim_);
  for (const auto& stage : stages_) stage.addTo(x, s);
  return s;
}

template <typename Scalar>
typename MultiStageSurrogateTpl<Scalar>::MatrixXs MultiStageSurrogateTpl<Scalar>::residual(
    const Eigen::Ref<const MatrixXs>& x, const Eigen::Ref<const MatrixXs>& y) const {
  if (y.rows() != x.rows() || y.cols() != output_dim_)
    throw InvalidArgument("surrogate: values are " + std::to_string(y.rows()) + " x " +
                          std::to_string(y.cols()) + ", expected " + std::to_string(x.rows()) +
                          " x " + std::to_string(output_dim_));
  return y - evaluateRows(x);
}

template <typename Scalar>
MultiStageSurrogateTpl<Scalar> MultiStageSurrogateTpl<Scalar>::transformed(
    const Eigen::Ref<const MatrixXs>& m) const {
  if (m.cols() != output_dim_)
    throw InvalidArgument("surrogate: transform has " + std::to_string(m.cols()) +
                          " columns, expected the output dimension " + std::to_string(output_dim_));
  MultiStageSurrogateTpl out(input_dim_, m.rows());
  for (const auto& stage : stages_) out.addStage(stage.transformed(m));
  return out;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_KERNELS_MULTI_STAGE_SURROGATE_HXX_
