// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_KERNELS_POWER_FUNCTION_HPP_
#define KFB_KERNELS_POWER_FUNCTION_HPP_

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "kfb/kernels/fwd.hpp"
#include "kfb/kernels/kernel-expansion.hpp"
#include "kfb/kernels/kernel.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief The power function of a kernel on a set of centres X: P(x)² = k(x, x) − k_X(x)ᵀ K⁻¹
/// k_X(x), K = k(X, X) — the worst error at x of the kernel interpolant of any function of unit
/// native-space norm. It is 0 on the centres and grows towards √k(x, x) away from them: how far
/// x is from the data, as the kernel sees it (docs/coverage.md, "Know when you are outside").
///
/// Built once from a Cholesky factor of K (O(n³); a tiny diagonal shift if K is numerically
/// singular), evaluated in O(n²) per point (a triangular solve): a diagnostic along a closed
/// loop, not for the feedback's hot path.
template <typename Scalar_>
class PowerFunctionTpl {
 public:
  using Scalar = Scalar_;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  /// \param[in] kernel k \param[in] centers n × d, one centre per row, n ≥ 1, finite
  /// \throws InvalidArgument for no centres or non-finite ones
  PowerFunctionTpl(const KernelTpl<Scalar>& kernel, MatrixXs centers);
  /// \brief The power function of an expansion's kernel on its centres, through its input map
  /// (P(x) is then the power at z = Lx).
  explicit PowerFunctionTpl(const KernelExpansionTpl<Scalar>& expansion);

  /// \brief P(x)² (clipped at 0 against rounding). \throws InvalidArgument for a wrong size
  Scalar squared(const Eigen::Ref<const VectorXs>& x) const;
  /// \brief P(x)/√k(x, x) ∈ [0, 1]: scale-free (0 on a centre, 1 where the data say nothing);
  /// 0 where k(x, x) = 0 (the linear kernels at x = 0, whose value is fixed there).
  Scalar relative(const Eigen::Ref<const VectorXs>& x) const;

  Eigen::Index numCenters() const { return expansion_.numCenters(); }
  Eigen::Index inputDim() const { return expansion_.inputDim(); }
  /// The diagonal shift added to K before the factorisation (0 unless K was singular).
  Scalar shift() const { return shift_; }

 private:
  // The kernel, centres and input map (P needs no coefficients: zero ones when built from the
  // centres), so that P maps and evaluates its points exactly as the expansion does.
  KernelExpansionTpl<Scalar> expansion_;
  VectorXs mapped(const Eigen::Ref<const VectorXs>& x) const;
  /// P² at the mapped point z, whose k(z, z) is `diagonal`.
  Scalar squaredAt(const VectorXs& z, Scalar diagonal) const;
  Eigen::LLT<MatrixXs> cholesky_;
  Scalar shift_ = 0;
};

}  // namespace kfb

#include "kfb/kernels/power-function.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::PowerFunctionTpl)

#endif  // KFB_KERNELS_POWER_FUNCTION_HPP_
