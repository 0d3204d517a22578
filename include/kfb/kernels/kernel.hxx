// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_KERNELS_KERNEL_HXX_
#define KFB_KERNELS_KERNEL_HXX_

#include <cmath>
#include <sstream>
#include <string>
#include <type_traits>

#include "kfb/errors.hpp"
#include "kfb/kernels/simd-kernel-column.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

inline std::string toString(KernelType type) {
  switch (type) {
    case KernelType::kLinear:
      return "linear";
    case KernelType::kGaussian:
      return "gauss";
    case KernelType::kLinearGaussian:
      return "lingauss";
  }
  return "unknown";
}

inline KernelType kernelTypeFromString(const std::string& name) {
  if (name == "linear") return KernelType::kLinear;
  if (name == "gauss") return KernelType::kGaussian;
  if (name == "lingauss") return KernelType::kLinearGaussian;
  throw InvalidArgument("kernel = \"" + name + "\" is unknown: expected linear, gauss or lingauss");
}

template <typename Scalar>
KernelTpl<Scalar> KernelTpl<Scalar>::linear() {
  return KernelTpl(KernelType::kLinear, Scalar(0));
}

template <typename Scalar>
KernelTpl<Scalar> KernelTpl<Scalar>::gaussian(Scalar gamma) {
  requirePositive("gamma", gamma);
  return KernelTpl(KernelType::kGaussian, gamma);
}

template <typename Scalar>
KernelTpl<Scalar> KernelTpl<Scalar>::linearGaussian(Scalar gamma) {
  requirePositive("gamma", gamma);
  return KernelTpl(KernelType::kLinearGaussian, gamma);
}

template <typename Scalar>
KernelTpl<Scalar> KernelTpl<Scalar>::make(KernelType type, Scalar gamma) {
  switch (type) {
    case KernelType::kLinear:
      return linear();
    case KernelType::kGaussian:
      return gaussian(gamma);
    case KernelType::kLinearGaussian:
      return linearGaussian(gamma);
  }
  throw InvalidArgument("kernel type = " + std::to_string(static_cast<int>(type)) +
                        " is unknown: expected 0 (linear), 1 (gauss) or 2 (lingauss)");
}

template <typename Scalar>
Scalar KernelTpl<Scalar>::operator()(const Eigen::Ref<const VectorXs>& x,
                                     const Eigen::Ref<const VectorXs>& y) const {
  if (x.size() != y.size())
    throw InvalidArgument("kernel: points of dimension " + std::to_string(x.size()) + " and " +
                          std::to_string(y.size()));
  using std::exp;
  const Scalar inner = x.dot(y);
  if (type_ == KernelType::kLinear) return inner;
  const Scalar radial = exp(-gamma_ * (x - y).squaredNorm());
  return type_ == KernelType::kGaussian ? radial : inner * radial;
}

template <typename Scalar>
template <typename InnerProducts, typename SquaredDistances>
void KernelTpl<Scalar>::applyRadialFactor(InnerProducts& g, const SquaredDistances& r2) const {
  // Coefficient-wise: each entry reads only its own inner product, so in-place is safe.
  if (type_ == KernelType::kGaussian)
    g = (-gamma_ * r2.max(Scalar(0))).exp();
  else if (type_ == KernelType::kLinearGaussian)
    g *= (-gamma_ * r2.max(Scalar(0))).exp();
}

template <typename Scalar>
typename KernelTpl<Scalar>::MatrixXs KernelTpl<Scalar>::matrix(
    const Eigen::Ref<const MatrixXs>& x, const Eigen::Ref<const MatrixXs>& y) const {
  MatrixXs out(x.rows(), y.rows());
  matrix(x, x.rowwise().squaredNorm(), y, y.rowwise().squaredNorm(), out);
  return out;
}

template <typename Scalar>
void KernelTpl<Scalar>::matrix(const Eigen::Ref<const MatrixXs>& x,
                               const Eigen::Ref<const VectorXs>& x_squared_norms,
                               const Eigen::Ref<const MatrixXs>& y,
                               const Eigen::Ref<const VectorXs>& y_squared_norms,
                               Eigen::Ref<MatrixXs> out) const {
  if (x.cols() != y.cols())
    throw InvalidArgument("kernel matrix: points of dimension " + std::to_string(x.cols()) +
                          " and " + std::to_string(y.cols()));
  if (x_squared_norms.size() != x.rows() || y_squared_norms.size() != y.rows() ||
      out.rows() != x.rows() || out.cols() != y.rows())
    throw InvalidArgument("kernel matrix: norms or output of the wrong size");
  out.noalias() = x * y.transpose();
  if (type_ == KernelType::kLinear) return;
  for (Eigen::Index j = 0; j < y.rows(); ++j) {
    auto g = out.col(j).array();
    applyRadialFactor(g, x_squared_norms.array() + y_squared_norms(j) - Scalar(2) * g);
  }
}

template <typename Scalar>
void KernelTpl<Scalar>::column(const Eigen::Ref<const MatrixXs>& x,
                               const Eigen::Ref<const VectorXs>& x_squared_norms,
                               const Eigen::Ref<const VectorXs>& y,
                               Eigen::Ref<VectorXs> out) const {
  if (x.cols() != y.size() || x_squared_norms.size() != x.rows() || out.size() != x.rows())
    throw InvalidArgument("kernel column: inconsistent sizes");
#ifdef KFB_EXPLICIT_INSTANTIATION  // the compiled library has the AVX2 code; header-only use not
  if constexpr (std::is_same<Scalar, double>::value) {
    if (internal::simdKernelColumn(type_, gamma_, x.data(), x.rows(), x.outerStride(), x.cols(),
                                   x_squared_norms.data(), y.data(), out.data()))
      return;
  }
#endif
  out.noalias() = x * y;
  if (type_ == KernelType::kLinear) return;
  auto g = out.array();
  applyRadialFactor(g, x_squared_norms.array() + y.squaredNorm() - Scalar(2) * g);
}

template <typename Scalar>
typename KernelTpl<Scalar>::VectorXs KernelTpl<Scalar>::diagonal(
    const Eigen::Ref<const MatrixXs>& x) const {
  if (type_ == KernelType::kGaussian) return VectorXs::Ones(x.rows());
  return x.rowwise().squaredNorm();
}

template <typename Scalar>
typename KernelTpl<Scalar>::VectorXs KernelTpl<Scalar>::gradient(
    const Eigen::Ref<const VectorXs>& x, const Eigen::Ref<const VectorXs>& y) const {
  if (x.size() != y.size())
    throw InvalidArgument("kernel gradient: points of dimension " + std::to_string(x.size()) +
                          " and " + std::to_string(y.size()));
  using std::exp;
  if (type_ == KernelType::kLinear) return y;
  const Scalar radial = exp(-gamma_ * (x - y).squaredNorm());
  // ∇ₓ exp(−γ‖x − y‖²) = −2γ(x − y)·exp(−γ‖x − y‖²)
  const VectorXs radial_gradient = (Scalar(-2) * gamma_ * radial) * (x - y);
  if (type_ == KernelType::kGaussian) return radial_gradient;
  return radial * y + x.dot(y) * radial_gradient;
}

template <typename Scalar>
std::string KernelTpl<Scalar>::describe() const {
  if (type_ == KernelType::kLinear) return "linear";
  std::ostringstream os;
  os.precision(6);  // a label; the exact γ is gamma()
  os << toString(type_) << "(gamma=" << gamma_ << ")";
  return os.str();
}

}  // namespace kfb
/// \endcond

#endif  // KFB_KERNELS_KERNEL_HXX_
