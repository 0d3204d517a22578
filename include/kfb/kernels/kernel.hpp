// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_KERNELS_KERNEL_HPP_
#define KFB_KERNELS_KERNEL_HPP_

#include <string>

#include <Eigen/Core>

#include "kfb/kernels/fwd.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief The kernels of the surrogate (paper section 4).
enum class KernelType {
  kLinear = 0,          ///< k(x, y) = ⟨x, y⟩ (positive semi-definite, rank ≤ d)
  kGaussian = 1,        ///< k(x, y) = exp(−γ‖x − y‖²)
  kLinearGaussian = 2,  ///< k(x, y) = ⟨x, y⟩·exp(−γ‖x − y‖²) (PSD; k(0, ·) ≡ 0)
};

/// \brief "linear", "gauss" or "lingauss" (the names the CLI and the file format's docs use).
std::string toString(KernelType type);
/// \brief Inverse of toString(). \throws InvalidArgument naming `name` for an unknown kernel.
KernelType kernelTypeFromString(const std::string& name);

/// \brief A scalar kernel k: R^d × R^d → R, shared by all outputs (the matrix-valued kernel is
/// k·I_q), with batch evaluation by matrix products.
///
/// Point sets are matrices with one point per **row** (N × d). Batch evaluation uses
/// ‖x − y‖² = ‖x‖² + ‖y‖² − 2⟨x, y⟩ with the squared norms precomputed (pass them in when the
/// same set is used many times, as VKOGA does); the difference is clipped at 0 so that rounding
/// never makes exp(−γr²) exceed 1. This loses relative accuracy in r² for nearly equal points,
/// which the kernel value does not feel (it is smooth in r²).
template <typename Scalar_>
class KernelTpl {
 public:
  using Scalar = Scalar_;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using RowVectorXs = Eigen::Matrix<Scalar, 1, Eigen::Dynamic>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  /// \brief ⟨x, y⟩.
  static KernelTpl linear();
  /// \brief exp(−γ‖x − y‖²). \throws InvalidArgument unless γ is finite and > 0.
  static KernelTpl gaussian(Scalar gamma);
  /// \brief ⟨x, y⟩·exp(−γ‖x − y‖²). \throws InvalidArgument unless γ is finite and > 0.
  static KernelTpl linearGaussian(Scalar gamma);
  /// \brief A kernel of the given type; γ is ignored (and stored as 0) for the linear kernel.
  static KernelTpl make(KernelType type, Scalar gamma);

  KernelType type() const { return type_; }
  /// The width γ of the Gaussian factor (0 for the linear kernel).
  Scalar gamma() const { return gamma_; }
  /// \brief Whether the kernel has a Gaussian factor (and so a γ).
  bool hasGamma() const { return type_ != KernelType::kLinear; }

  /// \brief k(x, y) for two points (vectors of equal length).
  Scalar operator()(const Eigen::Ref<const VectorXs>& x, const Eigen::Ref<const VectorXs>& y) const;

  /// \brief The kernel matrix K_ij = k(X_i, Y_j) (N × M) of the rows of X (N × d) and Y (M × d).
  MatrixXs matrix(const Eigen::Ref<const MatrixXs>& x, const Eigen::Ref<const MatrixXs>& y) const;
  /// \brief As matrix(), with the squared row norms given and the result written to `out`
  /// (N × M, preallocated): no allocation besides Eigen's GEMM blocking.
  void matrix(const Eigen::Ref<const MatrixXs>& x,
              const Eigen::Ref<const VectorXs>& x_squared_norms,
              const Eigen::Ref<const MatrixXs>& y,
              const Eigen::Ref<const VectorXs>& y_squared_norms,
              Eigen::Ref<MatrixXs> out) const;
  /// \brief The column k(X_i, y) (N) for one point y; `out` preallocated, allocation-free.
  ///
  /// The feedback law's hot loop. In the compiled library, for double on an x86-64 CPU with
  /// AVX2 and FMA, it runs code compiled for those, chosen at run time whatever the build's
  /// -march: the same values, and the same speed, in a portable and a native build
  /// (kfb/kernels/simd-kernel-column.hpp; exp within 2 ulp). Header-only use (the
  /// KernelFeedback::headers target) evaluates it with Eigen at the includer's -march.
  void column(const Eigen::Ref<const MatrixXs>& x,
              const Eigen::Ref<const VectorXs>& x_squared_norms,
              const Eigen::Ref<const VectorXs>& y,
              Eigen::Ref<VectorXs> out) const;
  /// \brief The diagonal k(X_i, X_i) (N) — ‖x‖² for the (lin×)linear kernels, 1 for the Gaussian.
  VectorXs diagonal(const Eigen::Ref<const MatrixXs>& x) const;
  /// \brief ∇ₓk(x, y) (d), for Hermite-type use.
  VectorXs gradient(const Eigen::Ref<const VectorXs>& x, const Eigen::Ref<const VectorXs>& y) const;

  /// \brief "linear", "gauss(γ=…)", "lingauss(γ=…)".
  std::string describe() const;

 private:
  KernelTpl(KernelType type, Scalar gamma) : type_(type), gamma_(gamma) {}
  /// Turns the inner products G (= ⟨x, y⟩) into kernel values in place, given r² = ‖x‖² + ‖y‖² −
  /// 2G.
  template <typename InnerProducts, typename SquaredDistances>
  void applyRadialFactor(InnerProducts& g, const SquaredDistances& r2) const;

  KernelType type_;
  Scalar gamma_;
};

}  // namespace kfb

#include "kfb/kernels/kernel.hxx"

KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::KernelTpl)

#endif  // KFB_KERNELS_KERNEL_HPP_
