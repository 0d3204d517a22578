// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_KERNELS_KERNEL_EXPANSION_HXX_
#define KFB_KERNELS_KERNEL_EXPANSION_HXX_

#include <algorithm>
#include <string>
#include <utility>

#include "kfb/errors.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
KernelExpansionTpl<Scalar>::KernelExpansionTpl(const Kernel& kernel,
                                               Eigen::Index input_dim,
                                               Eigen::Index output_dim)
    : kernel_(kernel) {
  if (input_dim < 1) internal::throwOutOfRange("input_dim", input_dim, "an integer >= 1");
  if (output_dim < 1) internal::throwOutOfRange("output_dim", output_dim, "an integer >= 1");
  centers_.resize(0, input_dim);
  coefficients_.resize(0, output_dim);
}

template <typename Scalar>
KernelExpansionTpl<Scalar>::KernelExpansionTpl(const Kernel& kernel,
                                               MatrixXs centers,
                                               MatrixXs coefficients)
    : kernel_(kernel), centers_(std::move(centers)), coefficients_(std::move(coefficients)) {
  if (centers_.cols() < 1) throw InvalidArgument("kernel expansion: centres of dimension 0");
  if (coefficients_.cols() < 1)
    throw InvalidArgument("kernel expansion: coefficients of output dimension 0");
  if (centers_.rows() != coefficients_.rows())
    throw InvalidArgument("kernel expansion: " + std::to_string(centers_.rows()) + " centres but " +
                          std::to_string(coefficients_.rows()) + " coefficient rows");
  requireAllFinite("kernel expansion: centres", centers_);
  requireAllFinite("kernel expansion: coefficients", coefficients_);
  center_squared_norms_ = centers_.rowwise().squaredNorm();
}

template <typename Scalar>
KernelExpansionTpl<Scalar>::KernelExpansionTpl(const Kernel& kernel,
                                               MatrixXs centers,
                                               MatrixXs coefficients,
                                               MatrixXs input_map)
    : KernelExpansionTpl(kernel, std::move(centers), std::move(coefficients)) {
  if (input_map.size() == 0) return;
  if (input_map.rows() != centers_.cols())
    throw InvalidArgument("kernel expansion: input map of " + std::to_string(input_map.rows()) +
                          " rows for centres of dimension " + std::to_string(centers_.cols()) +
                          " (expected L: r x d with r the centres' dimension)");
  requireAllFinite("kernel expansion: input map", input_map);
  input_map_ = std::move(input_map);
  diagonal_map_ = input_map_.rows() == input_map_.cols() && input_map_.isDiagonal(Scalar(0));
}

template <typename Scalar>
void KernelExpansionTpl<Scalar>::mapInput(const Eigen::Ref<const VectorXs>& x,
                                          Eigen::Ref<VectorXs> z) const {
  if (diagonal_map_)  // per-coordinate scales (kfb's velocity_scale): d products, not d²
    z = input_map_.diagonal().cwiseProduct(x);
  else if (hasInputMap())
    z.noalias() = input_map_ * x;
  else
    z = x;
}

template <typename Scalar>
typename KernelExpansionTpl<Scalar>::VectorXs KernelExpansionTpl<Scalar>::evaluate(
    const Eigen::Ref<const VectorXs>& x) const {
  requireSize("kernel expansion: x", x, inputDim());
  VectorXs k(numCenters());
  if (hasInputMap()) {
    VectorXs z(centerDim());
    mapInput(x, z);
    kernel_.column(centers_, center_squared_norms_, z, k);
  } else {
    kernel_.column(centers_, center_squared_norms_, x, k);
  }
  return coefficients_.transpose() * k;
}

template <typename Scalar>
typename KernelExpansionTpl<Scalar>::MatrixXs KernelExpansionTpl<Scalar>::evaluateRows(
    const Eigen::Ref<const MatrixXs>& x) const {
  MatrixXs out = MatrixXs::Zero(x.rows(), outputDim());
  addTo(x, out);
  return out;
}

template <typename Scalar>
void KernelExpansionTpl<Scalar>::addTo(const Eigen::Ref<const MatrixXs>& x,
                                       Eigen::Ref<MatrixXs> out) const {
  if (x.cols() != inputDim())
    throw InvalidArgument("kernel expansion: points of dimension " + std::to_string(x.cols()) +
                          ", expected " + std::to_string(inputDim()));
  if (out.rows() != x.rows() || out.cols() != outputDim())
    throw InvalidArgument("kernel expansion: output of the wrong size");
  if (numCenters() == 0 || x.rows() == 0) return;
  // Blocks of rows bound the kernel matrix to about 32 MB whatever the number of points.
  const Eigen::Index block = std::max<Eigen::Index>(
      1, std::min<Eigen::Index>(x.rows(), (Eigen::Index(1) << 22) / numCenters()));
  MatrixXs k(block, numCenters()), mapped;
  for (Eigen::Index begin = 0; begin < x.rows(); begin += block) {
    const Eigen::Index rows = std::min(block, x.rows() - begin);
    auto kb = k.topRows(rows);
    if (hasInputMap()) {
      mapped.noalias() = x.middleRows(begin, rows) * input_map_.transpose();
      kernel_.matrix(mapped, mapped.rowwise().squaredNorm(), centers_, center_squared_norms_, kb);
    } else {
      auto xb = x.middleRows(begin, rows);
      kernel_.matrix(xb, xb.rowwise().squaredNorm(), centers_, center_squared_norms_, kb);
    }
    out.middleRows(begin, rows).noalias() += kb * coefficients_;
  }
}

template <typename Scalar>
KernelExpansionTpl<Scalar> KernelExpansionTpl<Scalar>::transformed(
    const Eigen::Ref<const MatrixXs>& m) const {
  if (m.cols() != outputDim())
    throw InvalidArgument("kernel expansion: transform has " + std::to_string(m.cols()) +
                          " columns, expected the output dimension " + std::to_string(outputDim()));
  if (numCenters() == 0 && !hasInputMap()) return KernelExpansionTpl(kernel_, inputDim(), m.rows());
  return KernelExpansionTpl(kernel_, centers_, coefficients_ * m.transpose(), input_map_);
}

}  // namespace kfb
/// \endcond

#endif  // KFB_KERNELS_KERNEL_EXPANSION_HXX_
