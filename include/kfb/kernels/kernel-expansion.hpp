// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_KERNELS_KERNEL_EXPANSION_HPP_
#define KFB_KERNELS_KERNEL_EXPANSION_HPP_

#include <Eigen/Core>

#include "kfb/kernels/fwd.hpp"
#include "kfb/kernels/kernel.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief One vector-valued kernel expansion s(x) = Σⱼ αⱼ k(x, cⱼ) ∈ R^q, with centres cⱼ ∈ R^d
/// (rows of an n × d matrix) and coefficients αⱼ (rows of an n × q matrix).
///
/// This is one stage of a MultiStageSurrogateTpl. An expansion with no centres is the zero
/// function (it still knows d and q).
template <typename Scalar_>
class KernelExpansionTpl {
 public:
  using Scalar = Scalar_;
  using Kernel = KernelTpl<Scalar>;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  /// \brief The zero expansion R^d → R^q.
  KernelExpansionTpl(const Kernel& kernel, Eigen::Index input_dim, Eigen::Index output_dim);
  /// \param[in] kernel the kernel k
  /// \param[in] centers n × d, finite  \param[in] coefficients n × q, finite
  /// \throws InvalidArgument for mismatched sizes or non-finite entries.
  KernelExpansionTpl(const Kernel& kernel, MatrixXs centers, MatrixXs coefficients);

  const Kernel& kernel() const { return kernel_; }
  Eigen::Index inputDim() const { return centers_.cols(); }
  Eigen::Index outputDim() const { return coefficients_.cols(); }
  Eigen::Index numCenters() const { return centers_.rows(); }
  const MatrixXs& centers() const { return centers_; }
  const MatrixXs& coefficients() const { return coefficients_; }
  /// Squared norms of the centres (precomputed for evaluation).
  const VectorXs& centerSquaredNorms() const { return center_squared_norms_; }

  /// \brief s(x) (q). \throws InvalidArgument if x has the wrong size.
  VectorXs evaluate(const Eigen::Ref<const VectorXs>& x) const;
  /// \brief s at the rows of X (N × d) → N × q, by one kernel matrix and one GEMM, in blocks of
  /// rows so that the kernel matrix stays small.
  MatrixXs evaluateRows(const Eigen::Ref<const MatrixXs>& x) const;
  /// \brief Adds s at the rows of X to `out` (N × q): the residual bookkeeping of the stages.
  void addTo(const Eigen::Ref<const MatrixXs>& x, Eigen::Ref<MatrixXs> out) const;

  /// \brief The expansion of x ↦ M·s(x) (M is q' × q): only the coefficients change
  /// (α ← α Mᵀ), which is how a constant linear map is folded in once.
  KernelExpansionTpl transformed(const Eigen::Ref<const MatrixXs>& m) const;

 private:
  Kernel kernel_;
  MatrixXs centers_, coefficients_;
  VectorXs center_squared_norms_;
};

}  // namespace kfb

#include "kfb/kernels/kernel-expansion.hxx"

KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::KernelExpansionTpl)

#endif  // KFB_KERNELS_KERNEL_EXPANSION_HPP_
