// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_KERNELS_POWER_FUNCTION_HXX_
#define KFB_KERNELS_POWER_FUNCTION_HXX_

#include <algorithm>
#include <cmath>
#include <limits>

#include "kfb/errors.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

namespace internal {
// The expansion of `centers` with zero coefficients (P needs none), the centres checked first
// with the power function's messages.
template <typename Scalar, typename Matrix>
KernelExpansionTpl<Scalar> centersOnlyExpansion(const KernelTpl<Scalar>& kernel, Matrix centers) {
  if (centers.rows() < 1)
    throw InvalidArgument("PowerFunction: centers has no rows: expected at least one centre");
  requireAllFinite("centers", centers);
  const Eigen::Index n = centers.rows();
  return KernelExpansionTpl<Scalar>(kernel, std::move(centers), Matrix::Zero(n, 1));
}
}  // namespace internal

template <typename Scalar>
PowerFunctionTpl<Scalar>::PowerFunctionTpl(const KernelTpl<Scalar>& kernel, MatrixXs centers)
    : PowerFunctionTpl(internal::centersOnlyExpansion(kernel, std::move(centers))) {}

template <typename Scalar>
PowerFunctionTpl<Scalar>::PowerFunctionTpl(const KernelExpansionTpl<Scalar>& expansion)
    : expansion_(expansion) {
  const MatrixXs& centers = expansion_.centers();
  if (centers.rows() < 1)
    throw InvalidArgument("PowerFunction: the expansion has no centres: expected at least one");
  MatrixXs gram = expansion_.kernel().matrix(centers, centers);
  cholesky_.compute(gram);
  // Greedy centres keep K invertible in exact arithmetic; rounding may not. Shift by a few ulps
  // of its scale until it factorises: P then errs on the large side by about √shift.
  const Scalar scale = std::max(gram.diagonal().cwiseAbs().maxCoeff(), Scalar(1));
  for (Scalar s = 100 * std::numeric_limits<Scalar>::epsilon() * scale;
       cholesky_.info() != Eigen::Success && s < Scalar(1e-6) * scale; s *= 10) {
    shift_ = s;
    cholesky_.compute(gram + s * MatrixXs::Identity(gram.rows(), gram.cols()));
  }
  if (cholesky_.info() != Eigen::Success)
    throw NumericalError("PowerFunction: the kernel matrix of the " +
                         std::to_string(centers.rows()) +
                         " centres is not positive definite even with a diagonal shift of 1e-6 "
                         "of its scale (repeated centres?)");
}

template <typename Scalar>
typename PowerFunctionTpl<Scalar>::VectorXs PowerFunctionTpl<Scalar>::mapped(
    const Eigen::Ref<const VectorXs>& x) const {
  requireSize("x", x, inputDim());
  VectorXs z(expansion_.centerDim());
  expansion_.mapInput(x, z);
  return z;
}

template <typename Scalar>
Scalar PowerFunctionTpl<Scalar>::squaredAt(const VectorXs& z, Scalar diagonal) const {
  VectorXs k(numCenters());
  expansion_.kernel().column(expansion_.centers(), expansion_.centerSquaredNorms(), z, k);
  cholesky_.matrixL().solveInPlace(k);  // v = L⁻¹ k_X(z): P² = k(z, z) − ‖v‖²
  return std::max(Scalar(0), diagonal - k.squaredNorm());
}

template <typename Scalar>
Scalar PowerFunctionTpl<Scalar>::squared(const Eigen::Ref<const VectorXs>& x) const {
  const VectorXs z = mapped(x);
  return squaredAt(z, expansion_.kernel()(z, z));
}

template <typename Scalar>
Scalar PowerFunctionTpl<Scalar>::relative(const Eigen::Ref<const VectorXs>& x) const {
  const VectorXs z = mapped(x);
  const Scalar diagonal = expansion_.kernel()(z, z);
  if (!(diagonal > 0)) return 0;
  return std::min(Scalar(1), std::sqrt(squaredAt(z, diagonal) / diagonal));
}

}  // namespace kfb
/// \endcond

#endif  // KFB_KERNELS_POWER_FUNCTION_HXX_
