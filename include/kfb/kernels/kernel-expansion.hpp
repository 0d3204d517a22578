// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_KERNELS_KERNEL_EXPANSION_HPP_
#define KFB_KERNELS_KERNEL_EXPANSION_HPP_

#include <Eigen/Core>

#include "kfb/kernels/fwd.hpp"
#include "kfb/kernels/kernel.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief One vector-valued kernel expansion s(x) = Σⱼ αⱼ k(Lx, cⱼ) ∈ R^q, with centres cⱼ ∈ R^r
/// (rows of an n × r matrix), coefficients αⱼ (rows of an n × q matrix) and an optional input
/// map L (r × d; none means L = I and r = d).
///
/// The input map is the stage's metric: the kernel compares z = Lx, not x. A diagonal L that
/// shrinks the velocity half of a mechanical state makes a velocity offset count less than a
/// position offset of the same size (docs/coverage.md, "Metrics and budgets tried").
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
  /// \brief The expansion x ↦ Σⱼ αⱼ k(Lx, cⱼ).
  /// \param[in] kernel the kernel k
  /// \param[in] centers n × r, finite  \param[in] coefficients n × q, finite
  /// \param[in] input_map L, r × d with r = centers.cols(), finite; empty for none (L = I)
  /// \throws InvalidArgument as above, or for a map whose rows differ from the centres' dimension.
  KernelExpansionTpl(const Kernel& kernel,
                     MatrixXs centers,
                     MatrixXs coefficients,
                     MatrixXs input_map);

  const Kernel& kernel() const { return kernel_; }
  /// d: the dimension of x.
  Eigen::Index inputDim() const { return hasInputMap() ? input_map_.cols() : centers_.cols(); }
  /// r: the dimension of z = Lx and of the centres (d without an input map).
  Eigen::Index centerDim() const { return centers_.cols(); }
  Eigen::Index outputDim() const { return coefficients_.cols(); }
  Eigen::Index numCenters() const { return centers_.rows(); }
  const MatrixXs& centers() const { return centers_; }
  const MatrixXs& coefficients() const { return coefficients_; }
  bool hasInputMap() const { return input_map_.size() != 0; }
  /// L (r × d), or an empty matrix for none.
  const MatrixXs& inputMap() const { return input_map_; }
  /// Whether L is square and diagonal (then it is applied by d products).
  bool hasDiagonalInputMap() const { return diagonal_map_; }
  /// \brief z = Lx (x itself without an input map); `z` of size centerDim(), allocation-free.
  void mapInput(const Eigen::Ref<const VectorXs>& x, Eigen::Ref<VectorXs> z) const;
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
  /// (α ← α Mᵀ), which is how a constant linear map is folded in once. The input map is kept.
  KernelExpansionTpl transformed(const Eigen::Ref<const MatrixXs>& m) const;

 private:
  Kernel kernel_;
  MatrixXs centers_, coefficients_, input_map_;
  bool diagonal_map_ = false;
  VectorXs center_squared_norms_;
};

}  // namespace kfb

#include "kfb/kernels/kernel-expansion.hxx"

KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::KernelExpansionTpl)

#endif  // KFB_KERNELS_KERNEL_EXPANSION_HPP_
